#pragma once
// Where legd's files are at run time: in an installed layout (`cmake --install`, the .deb;
// also unpacked under another root, e.g. a test's scratch directory) found from the
// program's own location, else in the source tree this program was built from.
//
//   installed (prefix /usr)                      build tree
//   <prefix>/bin/legd                            build/daemon/app/legd
//   <prefix>/../etc/legd/legd.yaml               <source>/config/legd.yaml
//   <prefix>/share/legd/ (config/, controllers/, <source>/
//        scenarios/: the source tree's layout)
//   <prefix>/lib/<arch>/legd/controllers/        (plugins are named with --plugin)
//
// Not real-time code (file system calls).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace legd::paths {

/// The install prefix the running program sits in: the parent of its own directory when
/// that directory is <prefix>/bin and <prefix>/share/legd exists; nullopt in a build tree.
std::optional<std::filesystem::path> installed_prefix();

/// The default daemon configuration: installed, <prefix>/<confdir>/legd.yaml (/etc/legd
/// for the prefix /usr); in a build tree, <source>/config/legd.yaml.
std::filesystem::path default_config();

/// legd's read-only data, laid out as the source tree (config/, controllers/, scenarios/):
/// installed, <prefix>/share/legd; in a build tree, the source tree.
std::filesystem::path data_dir();

/// Where plugins named without a directory are looked for, in order: each directory of
/// the environment variable LEGD_PLUGIN_PATH (colon-separated), then, if installed,
/// <prefix>/<libdir>/legd/controllers.
std::vector<std::filesystem::path> plugin_dirs();

/// A plugin given as a bare name ("libimpedance_qp.so", or "impedance_qp" for
/// lib<name>.so) is searched in plugin_dirs(); the first file found wins. A name with a
/// '/' is a path and returned as it is; a bare name found nowhere is returned as it is
/// too (dlopen then searches the library path, and says so if that fails).
std::filesystem::path resolve_plugin(const std::filesystem::path& plugin);

}  // namespace legd::paths
