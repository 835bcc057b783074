// Run-time locations of legd's files (paths.hpp).

#include "legd/common/paths.hpp"

#include <cstdlib>
#include <system_error>

#include "legd/common/install_dirs.hpp"

namespace legd::paths {

namespace fs = std::filesystem;

std::optional<fs::path> installed_prefix() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return std::nullopt;
  const fs::path dir = exe.parent_path();
  const fs::path bindir = LEGD_INSTALL_BINDIR;
  if (dir.filename() != bindir.filename()) return std::nullopt;
  fs::path prefix = dir;
  for (auto it = bindir.begin(); it != bindir.end(); ++it) prefix = prefix.parent_path();
  if (!fs::is_directory(prefix / LEGD_INSTALL_DATADIR, ec)) return std::nullopt;
  return prefix;
}

fs::path default_config() {
  if (const auto prefix = installed_prefix()) {
    return (*prefix / LEGD_INSTALL_CONFDIR / "legd.yaml").lexically_normal();
  }
  return fs::path(LEGD_BUILD_SOURCE_DIR) / "config" / "legd.yaml";
}

fs::path data_dir() {
  if (const auto prefix = installed_prefix()) return *prefix / LEGD_INSTALL_DATADIR;
  return LEGD_BUILD_SOURCE_DIR;
}

std::vector<fs::path> plugin_dirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("LEGD_PLUGIN_PATH"); env != nullptr) {
    const std::string list = env;
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t end = std::min(list.find(':', start), list.size());
      if (end > start) dirs.emplace_back(list.substr(start, end - start));
      start = end + 1;
    }
  }
  if (const auto prefix = installed_prefix()) dirs.push_back(*prefix / LEGD_INSTALL_PLUGINDIR);
  return dirs;
}

fs::path resolve_plugin(const fs::path& plugin) {
  const std::string name = plugin.string();
  if (name.empty() || name.find('/') != std::string::npos) return plugin;
  std::error_code ec;
  for (const fs::path& dir : plugin_dirs()) {
    for (const fs::path& candidate : {dir / name, dir / ("lib" + name + ".so")}) {
      if (fs::is_regular_file(candidate, ec)) return candidate;
    }
  }
  return plugin;
}

}  // namespace legd::paths
