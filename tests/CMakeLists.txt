include(GoogleTest)

# Test helpers shared by every layer's tests: symbol rendering through libqrencode (an independent
# encoder), synthetic image distortions, corpus location.
add_library(waymark_testkit STATIC testkit/qr_render.cpp testkit/corpus.cpp)
target_include_directories(waymark_testkit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(waymark_testkit PUBLIC waymark_devices waymark_core GTest::gtest)
target_compile_definitions(waymark_testkit PUBLIC
  WAYMARK_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")

function(waymark_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE waymark_testkit ${T_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
endfunction()

waymark_test(core_qr_test SOURCES core/qr_codec_test.cpp core/qr_symbols_test.cpp LABELS core)
waymark_test(core_vision_test SOURCES core/vision_stages_test.cpp core/vision_synthetic_test.cpp
             core/pass_order_test.cpp core/vision_many_codes_test.cpp
             LABELS core)
waymark_test(core_common_test SOURCES core/common_test.cpp core/yaml_files_test.cpp core/cli_table_test.cpp LABELS core)
waymark_test(core_loc_test SOURCES core/loc_test.cpp LABELS core)
waymark_test(core_nav_test SOURCES core/nav_test.cpp LABELS core)
waymark_test(core_record_test SOURCES core/record_test.cpp core/mcap_plain_test.cpp core/bus_test.cpp
             core/topics_test.cpp LABELS core)
# The topic-name check reads app/ and core/.
target_compile_definitions(core_record_test PRIVATE WAYMARK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
waymark_test(core_mission_test SOURCES core/mission_test.cpp LABELS core)
waymark_test(core_survey_test SOURCES core/survey_test.cpp LABELS core)
waymark_test(core_fleet_test SOURCES core/fleet_test.cpp LIBS nlohmann_json::nlohmann_json LABELS core)
waymark_test(devices_test SOURCES devices/image_file_test.cpp devices/decoders_test.cpp
             LABELS devices)
waymark_test(devices_link_test SOURCES devices/arcos_test.cpp devices/arcos_client_test.cpp devices/scip_test.cpp
             devices/transport_test.cpp devices/robot_model_test.cpp LABELS devices)
# The real clients against the simulated servers through injected line noise (two of these run
# for a minute each).
waymark_test(devices_noise_test SOURCES devices/link_noise_test.cpp LABELS devices)
waymark_test(devices_sim_test SOURCES devices/sim_test.cpp devices/camera_test.cpp devices/nav_link_test.cpp
             devices/wall_trial_test.cpp
             LABELS devices)
target_compile_definitions(devices_sim_test PRIVATE WAYMARK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
waymark_test(corpus_test SOURCES core/corpus_regression_test.cpp LABELS corpus)
add_subdirectory(app)
add_subdirectory(gui)

# An ARCOS client written apart from ours (Python, from docs/arcos.md) drives waymark-sim;
# a SCIP client written the same way reads its laser.
find_program(PYTHON3 python3)
if(PYTHON3)
  add_test(NAME interop_arcos_probe
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interop/run_arcos_probe.sh
                   $<TARGET_FILE:waymark-sim> ${CMAKE_CURRENT_SOURCE_DIR}/interop/arcos_probe.py)
  set_tests_properties(interop_arcos_probe PROPERTIES LABELS devices TIMEOUT 60)
  # The same client against the simulator emulating legacy-unit models.
  set(probe ${CMAKE_CURRENT_SOURCE_DIR}/interop/run_arcos_probe.sh $<TARGET_FILE:waymark-sim>
            ${CMAKE_CURRENT_SOURCE_DIR}/interop/arcos_probe.py)
  foreach(model p3dx p3at amigo)
    add_test(NAME interop_arcos_probe_${model} COMMAND ${probe} ${model})
    set_tests_properties(interop_arcos_probe_${model} PROPERTIES LABELS devices TIMEOUT 60)
  endforeach()
  # The config packet's limits and accelerations against each model's row: the default robot
  # (no --robot-model) and every model of the table by name.
  add_test(NAME interop_arcos_probe_limits_default COMMAND ${probe} "" limits)
  set_tests_properties(interop_arcos_probe_limits_default PROPERTIES LABELS devices TIMEOUT 60)
  foreach(model p3dx-sh p3dx p3at-sh p3at peoplebot-sh powerbot-sh powerbot amigo-sh amigo
                patrolbot-sh seekurjr p2dx p2de p2at)
    add_test(NAME interop_arcos_probe_limits_${model} COMMAND ${probe} ${model} limits)
    set_tests_properties(interop_arcos_probe_limits_${model} PROPERTIES LABELS devices TIMEOUT 60)
  endforeach()
  # Every transducer against the probe's own cone cast in its room (sonar_world.yaml).
  foreach(model p3dx-sh p3at peoplebot-sh)
    add_test(NAME interop_arcos_probe_sonar_${model}
             COMMAND ${probe} ${model} sonar --world ${CMAKE_CURRENT_SOURCE_DIR}/interop/sonar_world.yaml)
    set_tests_properties(interop_arcos_probe_sonar_${model} PROPERTIES LABELS devices TIMEOUT 60)
  endforeach()
  # ESTOP from 500 mm/s within each model's stopping distance.
  foreach(model p3dx-sh p3at amigo)
    add_test(NAME interop_arcos_probe_estop_${model} COMMAND ${probe} ${model} estop)
    set_tests_properties(interop_arcos_probe_estop_${model} PROPERTIES LABELS devices TIMEOUT 60)
  endforeach()
  # Obstacle avoidance by sonar alone (no laser): the classic wander for 2 simulated minutes at
  # twice real time, in the default lab and among boxes; the runner fails on any contact the
  # simulator counts.
  add_test(NAME interop_arcos_probe_wander_default COMMAND ${probe} "" wander --speed 2)
  add_test(NAME interop_arcos_probe_wander_boxes
           COMMAND ${probe} "" wander --speed 2 --world ${CMAKE_CURRENT_SOURCE_DIR}/interop/boxes_world.yaml)
  set_tests_properties(interop_arcos_probe_wander_default interop_arcos_probe_wander_boxes
                       PROPERTIES LABELS devices TIMEOUT 240)
  add_test(NAME interop_arcos_probe_gripper COMMAND ${probe} "" gripper)
  set_tests_properties(interop_arcos_probe_gripper PROPERTIES LABELS devices TIMEOUT 90)
  # The client that sends OPEN once, on a bad cable (1e-3 bit errors a byte), ten fault seeds.
  # Seed 1 is left out on purpose: its first errors fall in the client's one OPEN (issue 28),
  # which no client that sends OPEN once can survive.
  foreach(seed 2 3 4 5 6 7 8 9 10 11)
    add_test(NAME interop_arcos_probe_noise_seed${seed}
             COMMAND ${probe} "" basic --line-noise 1e-3 --fault-seed ${seed})
    set_tests_properties(interop_arcos_probe_noise_seed${seed} PROPERTIES LABELS devices TIMEOUT 90)
  endforeach()
  # A SCIP 2.0 client written apart from ours (Python, from docs/scip2.md) reads the simulated
  # laser, and checks its ranges against its own ray cast of the probe's room.
  add_test(NAME interop_scip_probe
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interop/run_scip_probe.sh
                   $<TARGET_FILE:waymark-sim> ${CMAKE_CURRENT_SOURCE_DIR}/interop/scip_probe.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/interop/scip_world.yaml)
  set_tests_properties(interop_scip_probe PROPERTIES LABELS devices TIMEOUT 60)
endif()

# VDA 5050: a master control written apart from ours (Python with Debian's paho-mqtt, from the
# standard's text) tasks waymark-agent through a mosquitto broker of its own, and every message is
# validated against the standard's JSON schemas (python3-jsonschema). Debian's own python3: the
# packages are Debian's.
add_test(NAME interop_vda5050_master
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/interop/vda5050/master.py
                 $<TARGET_FILE:waymark-agent> ${CMAKE_SOURCE_DIR}/../shared/vda5050/json_schemas)
set_tests_properties(interop_vda5050_master PROPERTIES LABELS interop TIMEOUT 900
                     ENVIRONMENT "PATH=/usr/sbin:/usr/bin:/bin")

# Recordings read by the reference MCAP reader (TypeScript @mcap/core, @foxglove/rosmsg2-
# serialization), installed by scripts/waymark-dev into the build folder's npm/.
add_executable(interop_mcap_fixture interop/mcap_fixture.cpp)
target_link_libraries(interop_mcap_fixture PRIVATE waymark_core)
find_program(NODE node)
if(NODE)
  add_test(NAME interop_mcap_reader
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interop/run_mcap_reader.sh
                   $<TARGET_FILE:interop_mcap_fixture> $<TARGET_FILE:waymark-cli>
                   ${CMAKE_BINARY_DIR}/npm ${CMAKE_CURRENT_SOURCE_DIR}/interop/mcap/read_recording.mjs)
  set_tests_properties(interop_mcap_reader PROPERTIES LABELS interop TIMEOUT 180)
  add_test(NAME interop_foxglove_agent
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interop/run_agent_client.sh $<TARGET_FILE:waymark-agent>
                   ${CMAKE_BINARY_DIR}/npm ${CMAKE_CURRENT_SOURCE_DIR}/interop/agent/agent_client.mjs)
  set_tests_properties(interop_foxglove_agent PROPERTIES LABELS interop TIMEOUT 180)
  # The agent against a hostile raw WebSocket client (floods, bad Twists), and over wss://.
  add_test(NAME interop_agent_hostile
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interop/run_agent_client.sh $<TARGET_FILE:waymark-agent>
                   ${CMAKE_BINARY_DIR}/npm ${CMAKE_CURRENT_SOURCE_DIR}/interop/agent/hostile_client.mjs)
  set_tests_properties(interop_agent_hostile PROPERTIES LABELS interop TIMEOUT 300)
  add_test(NAME interop_agent_tls
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/interop/run_agent_client.sh --tls $<TARGET_FILE:waymark-agent>
                   ${CMAKE_BINARY_DIR}/npm ${CMAKE_CURRENT_SOURCE_DIR}/interop/agent/hostile_client.mjs)
  set_tests_properties(interop_agent_tls PROPERTIES LABELS interop TIMEOUT 300)
endif()
