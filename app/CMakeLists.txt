# Executables. waymark-cli: headless tools (decode, bench, …).
add_executable(waymark-cli cli/main.cpp cli/decode_command.cpp cli/bench_command.cpp
               cli/cli_common.cpp cli/loc_commands.cpp cli/bench_loc_command.cpp cli/nav_commands.cpp
               cli/experiment_command.cpp cli/record_commands.cpp cli/png_bench.cpp cli/info_command.cpp cli/replay_command.cpp
               cli/recover_command.cpp cli/survey_command.cpp cli/survey_drive.cpp
               cli/mapcheck_command.cpp cli/sheet_command.cpp)
target_include_directories(waymark-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(waymark-cli PRIVATE WAYMARK_VERSION="${PROJECT_VERSION}")
target_link_libraries(waymark-cli PRIVATE waymark_devices waymark_core)
install(TARGETS waymark-cli RUNTIME DESTINATION bin)

# waymark-sim: the simulated robot and laser over pseudo-terminals or TCP.
add_executable(waymark-sim sim/main.cpp)
target_compile_definitions(waymark-sim PRIVATE WAYMARK_VERSION="${PROJECT_VERSION}")
target_link_libraries(waymark-sim PRIVATE waymark_devices waymark_core)
install(TARGETS waymark-sim RUNTIME DESTINATION bin)

# waymark_console: the console's controller (no Qt): simulator, device clients, pipeline,
# localization and navigation on worker threads, snapshots for the window.
add_library(waymark_console STATIC console/console_controller.cpp console/controller_robot.cpp
            console/controller_mission.cpp console/link_tap.cpp console/robot_link.cpp console/sim_host.cpp console/mission_runner.cpp console/navigation_service.cpp console/localization.cpp console/laser_service.cpp
            console/calibration_session.cpp console/camera_service.cpp console/parameter_tables.cpp console/controller_cameras.cpp
            console/controller_record.cpp console/controller_replay.cpp console/controller_remote.cpp
            console/local_robot.cpp console/remote_robot.cpp console/robot_drive.cpp
            console/camera_deck.cpp console/tuning_service.cpp console/sim_controls.cpp console/recording_service.cpp
            console/remote_link.cpp console/remote_pose_watch.cpp console/foxglove_client.cpp console/token_file.cpp
            console/fleet_link.cpp console/survey_service.cpp)
target_include_directories(waymark_console PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The Foxglove WebSocket protocol, client (here) and server (the agent): Boost.Beast for the
# WebSocket, nlohmann/json for the protocol's JSON.
# wss:// (TLS), and the agent's token: OpenSSL.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED)
target_link_libraries(waymark_console PUBLIC waymark_devices waymark_core OpenSSL::SSL OpenSSL::Crypto
                      PRIVATE Boost::boost nlohmann_json::nlohmann_json)

# waymark-agent: the console's services headless on the robot, served over the Foxglove
# WebSocket protocol.
add_library(waymark_agent STATIC agent/foxglove_server.cpp agent/foxglove_session.cpp agent/agent_bridge.cpp
            agent/vda_link.cpp)
target_include_directories(waymark_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(waymark_agent PUBLIC waymark_console PRIVATE Boost::boost nlohmann_json::nlohmann_json)
add_executable(waymark-agent agent/main.cpp)
target_compile_definitions(waymark-agent PRIVATE WAYMARK_VERSION="${PROJECT_VERSION}")
target_link_libraries(waymark-agent PRIVATE waymark_agent)
install(TARGETS waymark-agent RUNTIME DESTINATION bin)

# waymark: the operator console (Qt Widgets window over the controller).
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)
add_library(waymark_gui STATIC gui/main_window.cpp gui/main_window_refresh.cpp gui/main_window_replay.cpp gui/main_window_tuning.cpp gui/main_window_cameras.cpp
            gui/estop_keys.cpp gui/main_window_remote.cpp gui/main_window_fleet.cpp gui/main_window_survey.cpp gui/main_window_estop.cpp gui/console_windows.cpp gui/state_banner.cpp
            gui/soak.cpp gui/soak_report.cpp gui/measure.cpp gui/waymark.qrc)
target_include_directories(waymark_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(waymark_gui PUBLIC waymark_console waymark_widgets Qt5::Widgets
                      PRIVATE X11::X11 X11::Xi X11::Xtst)
add_executable(waymark gui/main.cpp)
target_link_libraries(waymark PRIVATE waymark_gui)
install(TARGETS waymark RUNTIME DESTINATION bin)
