# stand_hold: an example legd controller plugin, built against the installed legd SDK.
#
#   cmake -S . -B build -DCMAKE_BUILD_TYPE=Release    # finds /usr/lib/<arch>/cmake/legd
#   cmake --build build
#   legd --plugin $PWD/build/libstand_hold.so --plugin-config $PWD/stand_hold.yaml
#
# (For an SDK under another root: -DCMAKE_PREFIX_PATH=<root>/usr.) README.md says more.
cmake_minimum_required(VERSION 3.20)
project(legd_stand_hold VERSION 0.1.0 LANGUAGES CXX)

find_package(legd 0.1 REQUIRED)

legd_add_controller_plugin(stand_hold SOURCES stand_hold.cpp)
target_compile_options(stand_hold PRIVATE -Wall -Wextra -Wpedantic)

# `cmake --install build` puts it where the daemon finds it by name (under this prefix).
install(TARGETS stand_hold LIBRARY DESTINATION ${LEGD_PLUGIN_INSTALL_DIR})
