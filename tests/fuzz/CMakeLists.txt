# libFuzzer targets (clang, -DWAYMARK_FUZZ=ON): one per reader of outside bytes. Built and run by
# `scripts/waymark-dev fuzz [SECONDS]`; the seed corpora and the regression inputs live beside
# them (corpus/<target>, regressions/<target>).
foreach(target arcos scip qr_bitstream pipeline payload files mcap vda)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_include_directories(fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${target} PRIVATE waymark_devices waymark_core)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_vda PRIVATE nlohmann_json::nlohmann_json)
