# Installation layout and the Debian package: `cpack -G DEB` in the build directory.
include(GNUInstallDirs)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/resources/worlds ${CMAKE_SOURCE_DIR}/resources/calibration
                  ${CMAKE_SOURCE_DIR}/resources/samples
        DESTINATION ${CMAKE_INSTALL_DATADIR}/waymark)
install(FILES io.github.waymark.Waymark.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES io.github.waymark.Waymark.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
install(FILES ${CMAKE_SOURCE_DIR}/resources/icons/waymark.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps RENAME io.github.waymark.Waymark.svg)
foreach(page waymark waymark-cli waymark-sim waymark-agent)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${page}.1.gz
                     COMMAND gzip -9n -c ${CMAKE_CURRENT_SOURCE_DIR}/man/${page}.1 > ${CMAKE_CURRENT_BINARY_DIR}/${page}.1.gz
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/man/${page}.1)
  list(APPEND WAYMARK_MAN_PAGES ${CMAKE_CURRENT_BINARY_DIR}/${page}.1.gz)
endforeach()
add_custom_target(waymark_man_pages ALL DEPENDS ${WAYMARK_MAN_PAGES})
install(FILES ${WAYMARK_MAN_PAGES} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_SOURCE_DIR}/README.md ${CMAKE_CURRENT_SOURCE_DIR}/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The agent's unit, not enabled by the package: `systemctl enable --now waymark-agent`.
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/waymark-agent.service DESTINATION /lib/systemd/system)
# A native package's changelog, as Debian keeps it (gzip -9n: the same bytes each build).
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz
                   COMMAND gzip -9n -c ${CMAKE_CURRENT_SOURCE_DIR}/changelog > ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/changelog)
add_custom_target(waymark_changelog ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_PACKAGE_NAME waymark)
set(CPACK_PACKAGE_VENDOR "Waymark")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Operator and tuning console for QR-guided mobile robots")
# Lines of at most 80 characters, as Debian's extended descriptions want them.
set(CPACK_PACKAGE_DESCRIPTION "Waymark reads QR targets and ceiling landmarks with the published
identification method and modern alternatives, localizes a robot from ceiling
codes, maps with a laser and navigates, and drives Pioneer (ARCOS) robots and
Hokuyo (SCIP 2.0) lasers over serial. It includes a simulator that speaks both
protocols over pseudo-terminals, session recording and replay (MCAP), and an
agent that serves the robot over the Foxglove WebSocket protocol.")
set(WAYMARK_MAINTAINER "Waymark maintainers <maintainers@users.noreply.waymark.example>"
    CACHE STRING "The Debian package's Maintainer")
set(CPACK_PACKAGE_CONTACT "${WAYMARK_MAINTAINER}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # runtime dependencies from the linked Debian libraries
# Loaded as plugins, so invisible to dpkg-shlibdeps: the SVG icon engine.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libqt5svg5")
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://github.com/waymark/waymark")
# Stripped, as Debian ships binaries (the build tree keeps the debug information).
set(CPACK_STRIP_FILES ON)
include(CPack)
