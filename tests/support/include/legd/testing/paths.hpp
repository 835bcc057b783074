#pragma once
// Paths to files of the source tree, for tests. ctest sets LEGD_SOURCE_DIR; without it
// (a test binary run by hand) the source dir compiled in is used.

#include <filesystem>

namespace legd::testing {

/// The repository's top-level directory.
std::filesystem::path source_dir();

/// A path relative to the repository's top-level directory, e.g. "config/legd.yaml".
std::filesystem::path source_path(const std::filesystem::path& relative);

}  // namespace legd::testing
