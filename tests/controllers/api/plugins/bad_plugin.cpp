// Broken plugins for the loader's refusal tests: one source, one defect per build,
// chosen by a compile definition. Written against the raw C table (not plugin.hpp) so
// each defect is exactly what a plugin built elsewhere could get wrong.
//   LEGD_BAD_ABI_VERSION   abi_version is not the host's
//   LEGD_BAD_STATE_SIZE    built against a legd_robot_state of a different size
//   LEGD_BAD_NULL_FUNCTION update and param_set are null
//   LEGD_BAD_NULL_TABLE    the entry point returns null
//   LEGD_BAD_NO_ENTRY      exports a misspelt entry point instead of the real one
//   LEGD_BAD_PARAM_TABLE   loads, but declares two parameters of the same name
//   LEGD_BAD_PARAM_DEFAULT loads, but declares a default outside its range
#include <cstdint>

#include "legd/controller/plugin_api.h"

namespace {

int instance_token = 0;

void* create() { return &instance_token; }
std::int32_t configure(void*, const char*, const legd_robot_info*, char*, std::size_t) { return 0; }
std::int32_t activate(void*, const legd_robot_state*) { return 0; }
std::int32_t update(void*, const legd_robot_state*, legd_controller_output*) { return 0; }
std::int32_t deactivate(void*) { return 0; }
void destroy(void*) {}
#if defined(LEGD_BAD_PARAM_TABLE) || defined(LEGD_BAD_PARAM_DEFAULT)
std::uint32_t param_count(const void*) { return 2; }
std::int32_t param_describe(const void*, std::uint32_t index, legd_param_desc* d) {
  if (index >= 2) return LEGD_STATUS_INVALID_ARGUMENT;
  *d = legd_param_desc{};
  d->name[0] = 'g';
  d->name[1] = index == 0 ? 'a' : 'b';
  d->min = 0.0;
  d->max = 10.0;
  d->default_value = 1.0;
#if defined(LEGD_BAD_PARAM_TABLE)
  d->name[1] = 'a';  // "ga" twice
#else
  if (index == 1) d->default_value = 11.0;
#endif
  return LEGD_STATUS_OK;
}
#else
std::uint32_t param_count(const void*) { return 0; }
std::int32_t param_describe(const void*, std::uint32_t, legd_param_desc*) {
  return LEGD_STATUS_INVALID_ARGUMENT;
}
#endif
std::int32_t param_get(const void*, std::uint32_t, double*) { return LEGD_STATUS_INVALID_ARGUMENT; }
std::int32_t param_set(void*, std::uint32_t, double) { return LEGD_STATUS_INVALID_ARGUMENT; }

legd_controller_api make_table() {
  legd_controller_api api{};
  api.abi_version = LEGD_CONTROLLER_ABI_VERSION;
  api.sizeof_api = sizeof(legd_controller_api);
  api.sizeof_robot_info = sizeof(legd_robot_info);
  api.sizeof_robot_state = sizeof(legd_robot_state);
  api.sizeof_controller_output = sizeof(legd_controller_output);
  api.sizeof_param_desc = sizeof(legd_param_desc);
  api.name = "bad_plugin";
  api.version = "0.0.1";
  api.create = &create;
  api.configure = &configure;
  api.activate = &activate;
  api.update = &update;
  api.deactivate = &deactivate;
  api.destroy = &destroy;
  api.param_count = &param_count;
  api.param_describe = &param_describe;
  api.param_get = &param_get;
  api.param_set = &param_set;
#if defined(LEGD_BAD_ABI_VERSION)
  api.abi_version = LEGD_CONTROLLER_ABI_VERSION + 6;
#elif defined(LEGD_BAD_STATE_SIZE)
  api.sizeof_robot_state = sizeof(legd_robot_state) + 8;
#elif defined(LEGD_BAD_NULL_FUNCTION)
  api.update = nullptr;
  api.param_set = nullptr;
#endif
  return api;
}

[[maybe_unused]] const legd_controller_api table = make_table();

}  // namespace

#if defined(LEGD_BAD_NO_ENTRY)
extern "C" LEGD_PLUGIN_EXPORT const legd_controller_api* legd_controller_entry_misspelt(void) {
  return &table;
}
#elif defined(LEGD_BAD_NULL_TABLE)
extern "C" const legd_controller_api* legd_controller_entry(void) { return nullptr; }
#else
extern "C" const legd_controller_api* legd_controller_entry(void) { return &table; }
#endif
