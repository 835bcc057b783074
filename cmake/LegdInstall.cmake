# install() rules (cmake/LegdInstallDirs.cmake has the directories): what `cmake --install`
# and the .deb put where. The layout the programs expect (legd/common/paths.hpp):
#
#   bin/                         the daemon, the simulator, the tools, legd-lcm-spy
#   lib/legd/controllers/        the controller plugins shipped here (found by bare name)
#   share/legd/                  the source tree's config/ (legd.yaml, robot/*.urdf),
#                                controllers/<name>/*.yaml and scenarios/: pristine copies
#   /etc/legd/                   legd.yaml and the plugin's YAML, the daemon's live config
#   lib/systemd/system/          legd.service;  lib/sysusers.d/legd.conf: the user legd
#   include/legd/controller/     the plugin SDK's headers; lib/<arch>/cmake/legd: its package
#   share/man/man1/              a man page per program (cmake/LegdManPages.cmake)
#   share/doc/legd/              README, docs/*.md, examples (SDK plugin, networkd files)
#   share/java/legd-msgs.jar     the LCM types for lcm-spy (tools/lcm/java)

# ---- programs ----
set(legd_installed_programs legd legd-sim legd-sim-demo legd-scenario legd-bus-budget
    legd-can-record legd-can-replay legd-spy legd-tune legd-ctl legd-plot)
foreach(program IN LISTS legd_installed_programs)
  if(TARGET ${program})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()

# ---- controller plugins: every MODULE library under controllers/ (tests' plugins are not) ----
function(legd_collect_plugins dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  set(found ${${out}})
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "MODULE_LIBRARY")
      list(APPEND found ${target})
    endif()
  endforeach()
  foreach(sub IN LISTS subdirs)
    legd_collect_plugins(${sub} found)
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
set(legd_shipped_plugins)
if(EXISTS ${PROJECT_BINARY_DIR}/controllers)
  legd_collect_plugins(${PROJECT_SOURCE_DIR}/controllers legd_shipped_plugins)
endif()
foreach(plugin IN LISTS legd_shipped_plugins)
  install(TARGETS ${plugin} LIBRARY DESTINATION ${LEGD_INSTALL_PLUGINDIR})
endforeach()

# ---- the plugin SDK: headers, find_package(legd), the example ----
if(TARGET legd_controller_api)
  install(FILES controllers/api/include/legd/controller/plugin_api.h
                controllers/api/include/legd/controller/plugin.hpp
                controllers/api/include/legd/controller/envelope.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/legd/controller)
  file(STRINGS controllers/api/include/legd/controller/plugin_api.h abi_line
       REGEX "^#define LEGD_CONTROLLER_ABI_VERSION ")
  string(REGEX REPLACE ".* ([0-9]+)u?.*" "\\1" LEGD_CONTROLLER_ABI_VERSION "${abi_line}")
  include(CMakePackageConfigHelpers)
  configure_package_config_file(cmake/legdConfig.cmake.in ${PROJECT_BINARY_DIR}/installed/legdConfig.cmake
                                INSTALL_DESTINATION ${LEGD_INSTALL_CMAKEDIR}
                                PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
  # 0.x: a new minor version may change the ABI (the loader refuses a mismatch anyway).
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/installed/legdConfigVersion.cmake
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/installed/legdConfig.cmake
                ${PROJECT_BINARY_DIR}/installed/legdConfigVersion.cmake
                cmake/LegdPluginHelpers.cmake controllers/api/plugin.map
          DESTINATION ${LEGD_INSTALL_CMAKEDIR})
  install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
endif()

# ---- data: share/legd mirrors the source tree (scenario files name config/legd.yaml) ----
install(FILES config/legd.yaml DESTINATION ${LEGD_INSTALL_DATADIR}/config)
install(DIRECTORY config/robot DESTINATION ${LEGD_INSTALL_DATADIR}/config FILES_MATCHING PATTERN "*.urdf")
file(GLOB legd_plugin_yamls RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/controllers/*/*.yaml)
foreach(yaml IN LISTS legd_plugin_yamls)
  get_filename_component(dir ${yaml} DIRECTORY)
  install(FILES ${yaml} DESTINATION ${LEGD_INSTALL_DATADIR}/${dir})
endforeach()
install(DIRECTORY tools/scenario/scenarios/ DESTINATION ${LEGD_INSTALL_DATADIR}/scenarios
        FILES_MATCHING PATTERN "*.yaml")

# ---- /etc/legd: the daemon's config, its paths pointing into the installed layout ----
# config/legd.yaml names the URDF and the plugin's YAML relative to itself (the source
# tree); the installed copy names the URDF relative to /etc/legd (so it also works under
# a scratch root) and the plugin's YAML beside it. The plugin stays a bare name, found in
# the plugin directory.
file(READ ${PROJECT_SOURCE_DIR}/config/legd.yaml legd_yaml)
file(RELATIVE_PATH legd_urdf_rel ${LEGD_INSTALL_FULL_CONFDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/legd/config/robot/anymal_b.urdf)
set(legd_yaml_in "${legd_yaml}")
string(REPLACE "\n  urdf: robot/anymal_b.urdf " "\n  urdf: ${legd_urdf_rel} " legd_yaml "${legd_yaml}")
string(REPLACE "\n  config: ../controllers/impedance_qp/impedance_qp.yaml "
               "\n  config: impedance_qp.yaml " legd_yaml "${legd_yaml}")
string(FIND "${legd_yaml}" "urdf: ${legd_urdf_rel} " found_urdf)
string(FIND "${legd_yaml}" "config: impedance_qp.yaml " found_config)
if(found_urdf EQUAL -1 OR found_config EQUAL -1)
  message(FATAL_ERROR "config/legd.yaml: robot.urdf or controller.config is not what "
                      "cmake/LegdInstall.cmake rewrites for /etc/legd; update both together")
endif()
file(WRITE ${PROJECT_BINARY_DIR}/installed/etc/legd/legd.yaml
     "# Installed by legd from config/legd.yaml; paths rewritten for ${LEGD_INSTALL_FULL_CONFDIR}:\n"
     "# the URDF in ${CMAKE_INSTALL_FULL_DATADIR}/legd, the plugin's YAML beside this file,\n"
     "# the plugin in ${CMAKE_INSTALL_PREFIX}/${LEGD_INSTALL_PLUGINDIR}. The pristine copy:\n"
     "# ${CMAKE_INSTALL_FULL_DATADIR}/legd/config/legd.yaml.\n${legd_yaml}")
install(FILES ${PROJECT_BINARY_DIR}/installed/etc/legd/legd.yaml
              controllers/impedance_qp/impedance_qp.yaml
        DESTINATION ${LEGD_INSTALL_FULL_CONFDIR})

# ---- systemd: the unit, the user, CAN bring-up examples ----
set(LEGD_BIN_PATH ${CMAKE_INSTALL_FULL_BINDIR})
set(LEGD_CONF_PATH ${LEGD_INSTALL_FULL_CONFDIR})
set(LEGD_DOC_PATH ${CMAKE_INSTALL_FULL_DOCDIR})
set(LEGD_UNIT_PATH ${CMAKE_INSTALL_PREFIX}/${LEGD_INSTALL_UNITDIR}/legd.service)
set(LEGD_SYSUSERS_PATH ${CMAKE_INSTALL_PREFIX}/${LEGD_INSTALL_SYSUSERSDIR}/legd.conf)
configure_file(systemd/legd.service.in ${PROJECT_BINARY_DIR}/installed/legd.service @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/installed/legd.service DESTINATION ${LEGD_INSTALL_UNITDIR})
install(FILES systemd/legd.sysusers DESTINATION ${LEGD_INSTALL_SYSUSERSDIR} RENAME legd.conf)
install(DIRECTORY systemd/networkd/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples/systemd-networkd)

# ---- docs ----
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
file(GLOB legd_docs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
install(FILES ${legd_docs} DESTINATION ${CMAKE_INSTALL_DOCDIR})
