# legd::common: logging set-up for non-real-time threads and invariant checks.
find_package(spdlog REQUIRED)
legd_add_library(common STATIC SOURCES src/logging.cpp DEPS spdlog::spdlog)
