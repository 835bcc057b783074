#include "legd/testing/paths.hpp"

#include <cstdlib>

namespace legd::testing {

std::filesystem::path source_dir() {
  if (const char* env = std::getenv("LEGD_SOURCE_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return LEGD_DEFAULT_SOURCE_DIR;
}

std::filesystem::path source_path(const std::filesystem::path& relative) {
  return source_dir() / relative;
}

}  // namespace legd::testing
