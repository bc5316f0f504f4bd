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
install(FILES ${CMAKE_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(CPACK_PACKAGE_NAME waymark)
set(CPACK_PACKAGE_VENDOR "Waymark")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Operator and tuning console for QR-guided mobile robots")
set(CPACK_PACKAGE_DESCRIPTION "Waymark reads QR targets and ceiling landmarks with the published \
identification method and modern alternatives, localizes a robot from ceiling codes, maps with a \
laser and navigates, and drives Pioneer (ARCOS) robots and Hokuyo (SCIP 2.0) lasers over serial. \
It includes a simulator that speaks both protocols over pseudo-terminals.")
set(CPACK_PACKAGE_CONTACT "Waymark maintainers <waymark@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # runtime dependencies from the linked Debian libraries
# Loaded as plugins, so invisible to dpkg-shlibdeps: the SVG icon engine.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libqt5svg5")
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://github.com/waymark/waymark")
set(CPACK_DEBIAN_PACKAGE_STRIP_FILES ON)
include(CPack)
