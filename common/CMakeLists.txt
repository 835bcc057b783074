# legd::common: logging set-up for non-real-time threads and invariant checks.
find_package(spdlog REQUIRED)
legd_add_library(common STATIC SOURCES src/logging.cpp DEPS spdlog::spdlog)

# legd::cli: the command-line convention of every program (docs/cli.md), on CLI11.
find_package(CLI11 CONFIG REQUIRED)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/legd/common/version.hpp @ONLY)
legd_add_library(cli STATIC SOURCES src/cli.cpp DEPS CLI11::CLI11)
target_include_directories(legd_cli PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/include)

# legd::paths: where the installed (or the source tree's) config, data and plugins are.
include(GNUInstallDirs)
file(RELATIVE_PATH LEGD_INSTALL_CONFDIR_FROM_PREFIX ${CMAKE_INSTALL_PREFIX} ${LEGD_INSTALL_FULL_CONFDIR})
configure_file(install_dirs.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/legd/common/install_dirs.hpp @ONLY)
legd_add_library(paths STATIC SOURCES src/paths.cpp)
target_include_directories(legd_paths PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
