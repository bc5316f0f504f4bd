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

waymark_qt_test(gui_console_faults_test SOURCES console_faults_test.cpp LIBS waymark_gui)
add_test(NAME gui_console_faults COMMAND gui_console_faults_test)
set_tests_properties(gui_console_faults PROPERTIES LABELS gui TIMEOUT 120
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen")

waymark_qt_test(gui_hardware_test SOURCES hardware_test.cpp LIBS waymark_gui)
add_test(NAME gui_hardware_cameras COMMAND gui_hardware_test)
set_tests_properties(gui_hardware_cameras PROPERTIES LABELS gui TIMEOUT 60
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;WAYMARK_MAP_VIEW=painter")

waymark_qt_test(gui_vtk_map_test SOURCES vtk_map_test.cpp LIBS waymark_gui)
add_test(NAME gui_vtk_map COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_under_xvfb.sh $<TARGET_FILE:gui_vtk_map_test>)
set_tests_properties(gui_vtk_map PROPERTIES LABELS gui TIMEOUT 60 SKIP_RETURN_CODE 77)

waymark_qt_test(gui_estop_keys_test SOURCES estop_keys_test.cpp LIBS waymark_gui X11::X11 X11::Xtst)
add_test(NAME gui_estop_keys COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_under_xvfb.sh $<TARGET_FILE:gui_estop_keys_test>)
set_tests_properties(gui_estop_keys PROPERTIES LABELS gui TIMEOUT 60 SKIP_RETURN_CODE 77
                     ENVIRONMENT "WAYMARK_MAP_VIEW=painter")

# The soak's short share: 90 s of the scripted operator under Xvfb (the whole soak is
# `scripts/waymark-dev soak MINUTES`); it checks what the soak does, not its timings.
add_test(NAME soak_short COMMAND ${CMAKE_SOURCE_DIR}/tests/soak/run_soak.sh $<TARGET_FILE:waymark> 1.5
         ${CMAKE_CURRENT_BINARY_DIR}/soak-short --check)
set_tests_properties(soak_short PROPERTIES LABELS gui TIMEOUT 240 SKIP_RETURN_CODE 77)
# The calm run's share: 90 s of ordinary driving and recording, then standing still, with no
# fault injected: the log must hold no error and no warning (`waymark --soak 10 --soak-script
# calm` is the 10-minute run).
add_test(NAME soak_calm_short COMMAND ${CMAKE_SOURCE_DIR}/tests/soak/run_soak.sh $<TARGET_FILE:waymark> 1.5
         ${CMAKE_CURRENT_BINARY_DIR}/soak-calm-short --calm --check)
set_tests_properties(soak_calm_short PROPERTIES LABELS gui TIMEOUT 240 SKIP_RETURN_CODE 77)

# The fleet view (--fleet) against two VDA 5050 vehicles written apart from ours, on a broker of
# its own; they check what the console sends them against the standard's schemas.
waymark_qt_test(gui_fleet_console_test SOURCES fleet_console_test.cpp LIBS waymark_gui)
add_test(NAME gui_fleet_console
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fleet_console.sh $<TARGET_FILE:gui_fleet_console_test>
                 ${CMAKE_SOURCE_DIR}/tests/interop/vda5050/fake_fleet.py
                 ${CMAKE_SOURCE_DIR}/../shared/vda5050/json_schemas)
set_tests_properties(gui_fleet_console PROPERTIES LABELS "gui;interop" TIMEOUT 180)

# The Survey mode and the map check in the console; the CLI surveys the console's recording.
waymark_qt_test(gui_survey_test SOURCES survey_test.cpp LIBS waymark_gui)
add_test(NAME gui_survey COMMAND gui_survey_test)
set_tests_properties(gui_survey PROPERTIES LABELS gui TIMEOUT 420
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;WAYMARK_MAP_VIEW=painter;WAYMARK_CLI=$<TARGET_FILE:waymark-cli>")

waymark_qt_test(gui_replay_test SOURCES replay_test.cpp LIBS waymark_gui)
add_test(NAME gui_replay COMMAND gui_replay_test)
set_tests_properties(gui_replay PROPERTIES LABELS gui TIMEOUT 120
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;WAYMARK_MAP_VIEW=painter")

# The console as a remote: against waymark-agent on the simulator, through a relay whose cable
# the test pulls.
find_package(Qt5 REQUIRED COMPONENTS Network)
waymark_qt_test(gui_remote_test SOURCES remote_test.cpp LIBS waymark_gui Qt5::Network)
add_test(NAME gui_remote COMMAND gui_remote_test)
set_tests_properties(gui_remote PROPERTIES LABELS gui TIMEOUT 300
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;WAYMARK_MAP_VIEW=painter;WAYMARK_AGENT=$<TARGET_FILE:waymark-agent>")
# The benchmark of the same (not a test): a remote console's E-STOP key press to ESTOP on the wire.
add_executable(bench_remote_estop remote_estop_bench.cpp)
target_link_libraries(bench_remote_estop PRIVATE waymark_gui Qt5::Network Qt5::Test X11::X11 X11::Xtst)

# The console against a ROS 2 robot through foxglove_bridge, played by the protocol's reference
# server (node, from the build's npm/).
waymark_qt_test(gui_remote_bridge_test SOURCES remote_bridge_test.cpp LIBS waymark_gui)
add_test(NAME interop_foxglove_bridge_robot COMMAND gui_remote_bridge_test)
set_tests_properties(interop_foxglove_bridge_robot PROPERTIES LABELS "gui;interop" TIMEOUT 180
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;WAYMARK_MAP_VIEW=painter;WAYMARK_NPM=${CMAKE_BINARY_DIR}/npm;WAYMARK_CLI=$<TARGET_FILE:waymark-cli>;WAYMARK_ROS_ROBOT=${CMAKE_SOURCE_DIR}/tests/interop/bridge/ros_robot.mjs")

# Several robots on one console: two agents, one picked.
waymark_qt_test(gui_remote_fleet_test SOURCES remote_fleet_test.cpp LIBS waymark_gui Qt5::Network)
add_test(NAME gui_remote_fleet COMMAND gui_remote_fleet_test)
set_tests_properties(gui_remote_fleet PROPERTIES LABELS gui TIMEOUT 120
                     ENVIRONMENT "QT_QPA_PLATFORM=offscreen;WAYMARK_MAP_VIEW=painter;WAYMARK_AGENT=$<TARGET_FILE:waymark-agent>")

# The E-STOP from every dialog, chooser and menu of the console's list (app/gui/console_windows.h),
# through XTest; and its benchmark (not a test):
#   tests/gui/run_under_xvfb.sh build/tests/gui/bench_estop_everywhere [PRESSES]
waymark_qt_test(gui_estop_everywhere_test SOURCES estop_everywhere_test.cpp estop_everywhere.h LIBS waymark_gui X11::X11 X11::Xtst)
add_test(NAME gui_estop_everywhere COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_under_xvfb.sh $<TARGET_FILE:gui_estop_everywhere_test>)
set_tests_properties(gui_estop_everywhere PROPERTIES LABELS gui TIMEOUT 180 SKIP_RETURN_CODE 77
                     ENVIRONMENT "WAYMARK_MAP_VIEW=painter")
add_executable(bench_estop_everywhere estop_everywhere_bench.cpp estop_everywhere.h)
target_link_libraries(bench_estop_everywhere PRIVATE waymark_gui Qt5::Test X11::X11 X11::Xtst)

# No display: the console says so and exits with status 2 (not Qt's abort, rc 134).
add_test(NAME gui_no_display COMMAND sh -c "env -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM \"$0\" 2>&1; rc=$?; echo \"rc=$rc\"; [ $rc -eq 2 ]" $<TARGET_FILE:waymark>)
set_tests_properties(gui_no_display PROPERTIES LABELS gui TIMEOUT 30 PASS_REGULAR_EXPRESSION "no display: DISPLAY is not set.*rc=2")

# Remembered hardware is offered, not applied (issue 27): plain `waymark` is the simulator.
add_test(NAME gui_last_hardware COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/last_hardware_test.sh $<TARGET_FILE:waymark>)
set_tests_properties(gui_last_hardware PROPERTIES LABELS gui TIMEOUT 120)

# The window fits 1366x768, 1600x900 and 1920x1080 screens on a fresh configuration (issue 27).
add_test(NAME gui_fits_screen COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fits_screen_test.sh $<TARGET_FILE:waymark>
         $<TARGET_FILE:waymark-agent> $<TARGET_FILE:waymark-cli>)
set_tests_properties(gui_fits_screen PROPERTIES LABELS gui TIMEOUT 300)
