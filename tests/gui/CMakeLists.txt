# Console tests (Qt Test). Panels and the end-to-end console run offscreen; the VTK view needs an
# X server and runs under xvfb-run (skipped with a message where there is none).
set(CMAKE_AUTOMOC ON)
function(waymark_qt_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} Qt5::Test)
endfunction()

waymark_qt_test(gui_panels_test SOURCES panels_test.cpp LIBS waymark_widgets waymark_devices)
add_test(NAME gui_panels COMMAND gui_panels_test)
set_tests_properties(gui_panels PROPERTIES LABELS gui TIMEOUT 60
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;WAYMARK_MAP_VIEW=painter")

waymark_qt_test(gui_console_test SOURCES console_test.cpp LIBS waymark_gui)
add_test(NAME gui_console COMMAND gui_console_test)
set_tests_properties(gui_console PROPERTIES LABELS gui TIMEOUT 120
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

waymark_qt_test(gui_hardware_test SOURCES hardware_test.cpp LIBS waymark_gui)
add_test(NAME gui_hardware_cameras COMMAND gui_hardware_test)
set_tests_properties(gui_hardware_cameras PROPERTIES LABELS gui TIMEOUT 60
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;WAYMARK_MAP_VIEW=painter")

waymark_qt_test(gui_vtk_map_test SOURCES vtk_map_test.cpp LIBS waymark_widgets)
add_test(NAME gui_vtk_map COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_under_xvfb.sh $<TARGET_FILE:gui_vtk_map_test>)
set_tests_properties(gui_vtk_map PROPERTIES LABELS gui TIMEOUT 60 SKIP_RETURN_CODE 77)
