# The CLI's contract: exit codes, one JSON line per image in input order, bad files reported.
add_test(NAME cli_decode_contract
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_decode_test.sh $<TARGET_FILE:waymark-cli>
                 $<TARGET_FILE:cli_sample_writer>)
set_tests_properties(cli_decode_contract PROPERTIES LABELS app)
add_executable(cli_sample_writer cli_sample_writer.cpp)
target_link_libraries(cli_sample_writer PRIVATE waymark_testkit opencv_imgcodecs opencv_videoio)
add_test(NAME cli_loc_contract
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_loc_test.sh $<TARGET_FILE:waymark-cli>
                 $<TARGET_FILE:cli_sample_writer> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_loc_contract PROPERTIES LABELS app)
add_test(NAME cli_survey COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_survey_test.sh $<TARGET_FILE:waymark-cli>
         ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_survey PROPERTIES LABELS app)
add_test(NAME cli_nav_contract
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_nav_test.sh $<TARGET_FILE:waymark-cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_nav_contract PROPERTIES LABELS app)
# (No timeout of their own below: the suite's 600 s. On a machine at full load cpack, strip and
# lintian took over 180 s, which failed a package that was right.)
add_test(NAME packaging_deb COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(packaging_deb PROPERTIES LABELS app)
add_test(NAME cli_experiment_contract
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_experiment_test.sh $<TARGET_FILE:waymark-cli>)
set_tests_properties(cli_experiment_contract PROPERTIES LABELS app)
add_test(NAME cli_record_contract
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_record_test.sh $<TARGET_FILE:waymark-cli>)
set_tests_properties(cli_record_contract PROPERTIES LABELS app)
# The agent's server over wss:// with the console's client (certificates from the openssl tool),
# and its token at rest.
add_executable(agent_server_test agent_server_test.cpp)
target_link_libraries(agent_server_test PRIVATE waymark_agent GTest::gtest_main)
gtest_discover_tests(agent_server_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)
# The robot link's worker loop and link tap (the safety path's threads and locks).
add_executable(console_loop_test console_loop_test.cpp)
target_link_libraries(console_loop_test PRIVATE waymark_console GTest::gtest_main)
gtest_discover_tests(console_loop_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app TIMEOUT 60)
# The console controller's shape (issue 33): at most 30 public methods, no branch on the kind of
# robot, a console library that does not see widgets/, and buildUi split by panel.
add_test(NAME console_controller_shape COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/controller_shape_test.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(console_controller_shape PROPERTIES LABELS app)
# Habits kept (issue 33): no function over 100 lines, and the whole tree as the committed
# .clang-format leaves it.
add_test(NAME function_lengths COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/function_length_test.sh ${CMAKE_SOURCE_DIR} 100)
add_test(NAME format_check COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(function_lengths format_check PROPERTIES LABELS app)
# The robot ports' own answers: the replay's refusals, the local link's, the drive's E-STOP.
add_executable(robot_port_test robot_port_test.cpp)
target_link_libraries(robot_port_test PRIVATE waymark_console GTest::gtest_main)
gtest_discover_tests(robot_port_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)
# The console's parameter tables: names, ranges, and each table's profile (issue 33's one route).
add_executable(parameter_tables_test parameter_tables_test.cpp)
target_link_libraries(parameter_tables_test PRIVATE waymark_console GTest::gtest_main)
gtest_discover_tests(parameter_tables_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS app)

# --help, the man pages and the README list every option from one table per tool (issue 27):
# the docs hold exactly what each tool's table prints (scripts/gen-option-docs writes them).
add_test(NAME docs_options COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/gen-option-docs ${CMAKE_BINARY_DIR} --check)
set_tests_properties(docs_options PROPERTIES LABELS app TIMEOUT 60)

# Every tool refuses a value it cannot read, with status 2 and the option named (issue 27).
add_test(NAME tools_refuse_bad_values COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_values_test.sh
         $<TARGET_FILE:waymark> $<TARGET_FILE:waymark-agent> $<TARGET_FILE:waymark-sim>)
set_tests_properties(tools_refuse_bad_values PROPERTIES LABELS app TIMEOUT 120)
