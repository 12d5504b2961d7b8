# The Debian package of the installed tree (app/CMakeLists.txt): `cpack` in a build directory, or
# `scripts/dev package [aarch64]`, writes robotd_<version>_<arch>.deb, the architecture the build
# is for (a cross build's toolchain file names it: CPACK_DEBIAN_PACKAGE_ARCHITECTURE).
# Depends: from dpkg-shlibdeps on robotd and robot (libc6, libstdc++6, the hardware libraries the
# build found), plus iproute2 for robotd-can.service. Maintainer scripts: app/package/.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME robotd)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "robotd maintainers <robotd@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "robot controller daemon (robotd) and offline tools (robot)")
set(CPACK_PACKAGE_DESCRIPTION "robotd runs a mobile robot's drivers, estimators and control loops as a
systemd service with real-time threads and a watchdog; robot runs the same library code offline
on recordings, images and maps. The package creates the robotd system user and enables (but does
not start) robotd.service and robotd-can.service.")
set(CPACK_PACKAGING_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # robotd_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "iproute2, passwd")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd, udev")
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS OFF)
set(CPACK_STRIP_FILES ON)  # the debug information stays in the build tree
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${PROJECT_SOURCE_DIR}/app/package/postinst ${PROJECT_SOURCE_DIR}/app/package/prerm
  ${PROJECT_SOURCE_DIR}/app/package/postrm ${PROJECT_SOURCE_DIR}/app/package/conffiles)
# Only the install tree robotd and robot need (no test or benchmark files are installed anyway).
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};${PROJECT_NAME};ALL;/")
include(CPack)
