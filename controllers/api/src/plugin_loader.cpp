// ControllerPlugin::load: dlopen, the entry point, and every check of the table.
#include <dlfcn.h>

#include <cstring>
#include <string>
#include <vector>

#include "legd/controller/loader.hpp"

namespace legd::controller {
namespace {

// (Built by appending: GCC 12's -Wrestrict misfires on "literal" + std::string&&.)
std::string describe(const std::filesystem::path& path) {
  std::string s = "controller plugin '";
  s += path.string();
  s += '\'';
  return s;
}

std::string dl_error() {
  const char* e = dlerror();
  return e != nullptr ? std::string(e) : std::string("(no dlerror text)");
}

// A plugin string: non-null, 1..63 printable characters.
bool plausible_string(const char* s) {
  if (s == nullptr) return false;
  const std::size_t n = strnlen(s, 64);
  if (n == 0 || n == 64) return false;
  for (std::size_t i = 0; i < n; ++i) {
    if (s[i] < 0x20 || s[i] > 0x7e) return false;
  }
  return true;
}

void check_size(std::vector<std::string>& problems, const char* type, std::uint32_t plugin,
                std::size_t host) {
  if (plugin != host) {
    problems.push_back("struct size mismatch: sizeof(" + std::string(type) + ") is " +
                       std::to_string(plugin) + " in the plugin, " + std::to_string(host) +
                       " in the host");
  }
}

}  // namespace

std::shared_ptr<const ControllerPlugin> ControllerPlugin::load(const std::filesystem::path& path) {
  const std::string what = describe(path);
  if (path.empty()) throw PluginError("controller plugin: empty path");

  dlerror();  // clear a stale error
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) throw PluginError("cannot load " + what + ": " + dl_error());

  // From here on every refusal closes the handle.
  struct Closer {
    void* h;
    ~Closer() {
      if (h != nullptr) dlclose(h);
    }
  } closer{handle};

  dlerror();
  void* sym = dlsym(handle, LEGD_CONTROLLER_ENTRY_SYMBOL);
  if (sym == nullptr) {
    throw PluginError(what +
                      " has no entry point '" LEGD_CONTROLLER_ENTRY_SYMBOL
                      "' (not a legd controller plugin, or built without "
                      "LEGD_PLUGIN_EXPORT): " +
                      dl_error());
  }
  legd_controller_entry_fn entry = nullptr;
  static_assert(sizeof(entry) == sizeof(sym));
  std::memcpy(&entry, &sym, sizeof(entry));  // object -> function pointer (POSIX allows)

  const legd_controller_api* api = entry();
  if (api == nullptr)
    throw PluginError(what + ": " LEGD_CONTROLLER_ENTRY_SYMBOL "() returned null");

  // The first two fields are the same in every ABI version; read nothing else before
  // they match.
  if (api->abi_version != LEGD_CONTROLLER_ABI_VERSION) {
    throw PluginError(what + ": ABI version mismatch: plugin has " +
                      std::to_string(api->abi_version) + ", host expects " +
                      std::to_string(LEGD_CONTROLLER_ABI_VERSION) +
                      " (rebuild the plugin against this legd's plugin_api.h)");
  }
  std::vector<std::string> problems;
  check_size(problems, "legd_controller_api", api->sizeof_api, sizeof(legd_controller_api));
  if (!problems.empty()) throw PluginError(what + ": " + problems.front());
  check_size(problems, "legd_robot_info", api->sizeof_robot_info, sizeof(legd_robot_info));
  check_size(problems, "legd_robot_state", api->sizeof_robot_state, sizeof(legd_robot_state));
  check_size(problems, "legd_controller_output", api->sizeof_controller_output,
             sizeof(legd_controller_output));
  check_size(problems, "legd_param_desc", api->sizeof_param_desc, sizeof(legd_param_desc));

  if (!plausible_string(api->name)) {
    problems.push_back("name is null, empty, longer than 63 characters or not printable");
  }
  if (!plausible_string(api->version)) {
    problems.push_back("version is null, empty, longer than 63 characters or not printable");
  }

  std::string null_functions;
  const auto need = [&](bool present, const char* field) {
    if (!present) null_functions += null_functions.empty() ? field : std::string(", ") + field;
  };
  need(api->create != nullptr, "create");
  need(api->configure != nullptr, "configure");
  need(api->activate != nullptr, "activate");
  need(api->update != nullptr, "update");
  need(api->deactivate != nullptr, "deactivate");
  need(api->destroy != nullptr, "destroy");
  need(api->param_count != nullptr, "param_count");
  need(api->param_describe != nullptr, "param_describe");
  need(api->param_get != nullptr, "param_get");
  need(api->param_set != nullptr, "param_set");
  if (!null_functions.empty()) {
    problems.push_back("null function pointer(s) in the API table: " + null_functions);
  }

  if (!problems.empty()) {
    std::string message = what + " refused:";
    for (const std::string& p : problems) message += "\n  " + p;
    throw PluginError(message);
  }

  // Accepted: the plugin object owns the handle from here on.
  std::unique_ptr<ControllerPlugin> plugin(new ControllerPlugin(path, handle, api));
  closer.h = nullptr;
  return std::shared_ptr<const ControllerPlugin>(std::move(plugin));
}

ControllerPlugin::ControllerPlugin(std::filesystem::path path, void* handle,
                                   const legd_controller_api* api)
    : path_(std::move(path)),
      handle_(handle),
      api_(api),
      name_(api->name),
      version_(api->version) {}

ControllerPlugin::~ControllerPlugin() { dlclose(handle_); }

}  // namespace legd::controller
