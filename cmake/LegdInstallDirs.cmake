# Where `cmake --install` and the .deb put legd's files (GNUInstallDirs). The default
# prefix is /usr, the .deb's: configure with the prefix you install to, because the
# programs find their config, data and plugins relative to their own location and these
# directories (legd/common/paths.hpp). With prefix /usr the configuration goes to /etc/legd.
#
#   LEGD_INSTALL_DATADIR       share/legd: the source tree's config/, controllers/, scenarios/
#   LEGD_INSTALL_PLUGINDIR     lib/legd/controllers: controller plugins the daemon finds by name
#   LEGD_INSTALL_FULL_CONFDIR  /etc/legd: legd.yaml and the plugin's YAML (conffiles)
#   LEGD_INSTALL_CMAKEDIR      lib/<arch>/cmake/legd: the plugin SDK's CMake package
#   LEGD_INSTALL_UNITDIR       lib/systemd/system, LEGD_INSTALL_SYSUSERSDIR lib/sysusers.d
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix (the .deb's)" FORCE)
endif()
include(GNUInstallDirs)
set(LEGD_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/legd)
set(LEGD_INSTALL_PLUGINDIR lib/legd/controllers)
set(LEGD_INSTALL_FULL_CONFDIR ${CMAKE_INSTALL_FULL_SYSCONFDIR}/legd)
set(LEGD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/legd)
set(LEGD_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/legd)
set(LEGD_INSTALL_UNITDIR lib/systemd/system)
set(LEGD_INSTALL_SYSUSERSDIR lib/sysusers.d)
