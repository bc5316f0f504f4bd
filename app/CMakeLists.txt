# Executables. waymark-cli: headless tools (decode, bench, …).
add_executable(waymark-cli cli/main.cpp cli/decode_command.cpp cli/bench_command.cpp
               cli/cli_common.cpp cli/loc_commands.cpp cli/bench_loc_command.cpp cli/nav_commands.cpp)
target_include_directories(waymark-cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(waymark-cli PRIVATE waymark_devices waymark_core)
install(TARGETS waymark-cli RUNTIME DESTINATION bin)

# waymark-sim: the simulated robot and laser over pseudo-terminals or TCP.
add_executable(waymark-sim sim/main.cpp)
target_link_libraries(waymark-sim PRIVATE waymark_devices waymark_core)
install(TARGETS waymark-sim RUNTIME DESTINATION bin)
