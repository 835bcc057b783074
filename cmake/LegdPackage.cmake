# CPack: the .deb (`cpack -G DEB` in the build directory, or `cmake --build build
# --target package`). Its Depends come from dpkg-shlibdeps on the installed binaries
# (Debian's runtime library packages, e.g. liblcm1, libspdlog1.10, libmujoco2.2.2), plus
# systemd for the unit and the sysusers entry. The maintainer scripts create the user
# legd (systemd-sysusers) and reload systemd; the unit is not enabled or started: that is
# the operator's call on a robot (systemctl enable --now legd).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME legd)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "legd developers <legd@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "Real-time control stack for torque-controlled quadrupeds
 The legd daemon (a fixed 400 Hz loop over SocketCAN with a whole-body impedance + QP
 controller plugin, telemetry over LCM) as a systemd service, its configuration in
 /etc/legd, the impedance_qp plugin, the simulated robot, scenario runner, CAN log and
 LCM tools, man pages, and the SDK for controller plugins (headers, CMake package).")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd")
# Not needed to run the daemon; wanted by the tools around it.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "liblcm-bin, can-utils, gnuplot-nox")
# legd-lcm-spy: lcm-spy's classes, its chart library and a Java runtime.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "liblcm-java, libjchart2d-java, default-jre-headless")
configure_file(cmake/deb/conffiles.in ${PROJECT_BINARY_DIR}/deb/conffiles @ONLY)
foreach(script IN ITEMS postinst prerm postrm)
  configure_file(cmake/deb/${script} ${PROJECT_BINARY_DIR}/deb/${script} COPYONLY
                 FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                                  WORLD_READ WORLD_EXECUTE)
endforeach()
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_BINARY_DIR}/deb/conffiles ${PROJECT_BINARY_DIR}/deb/postinst
    ${PROJECT_BINARY_DIR}/deb/prerm ${PROJECT_BINARY_DIR}/deb/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
