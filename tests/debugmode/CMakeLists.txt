# libstdc++'s debug mode (-D_GLIBCXX_DEBUG: checked iterators, bounds, self-insertion, the order a
# sort or a map is handed) over the code whose interfaces hold no OpenCV, Eigen or yaml-cpp type:
# the robot link's framing, messages and client, the laser's SCIP codec, the transports, the bus,
# the MCAP writer and reader, and the QR codec. Debug mode changes the containers' layout, so a
# library built without it (OpenCV's InputArray reads our std::vector by its layout) cannot be
# linked in; GoogleTest is built here from Debian's own sources (googletest) with the same flags.
# Its own project: `scripts/waymark-dev debugmode` configures it into build-debugmode/.
cmake_minimum_required(VERSION 3.18)
project(waymark_debugmode C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
get_filename_component(WAYMARK ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

add_compile_definitions(_GLIBCXX_DEBUG _GLIBCXX_DEBUG_PEDANTIC)
add_compile_options(-O1 -g -Wall -Wextra -Wno-missing-field-initializers -Werror=unused-result)

set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
add_subdirectory(/usr/src/googletest googletest EXCLUDE_FROM_ALL)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)

file(GLOB QR ${WAYMARK}/core/qr/*.cpp)
file(GLOB TRANSPORT ${WAYMARK}/devices/transport/*.cpp)
add_library(waymark_nocv STATIC ${QR} ${TRANSPORT}
  ${WAYMARK}/core/common/cli_table.cpp ${WAYMARK}/core/common/json.cpp
  ${WAYMARK}/core/common/last_good.cpp
  ${WAYMARK}/core/common/params.cpp ${WAYMARK}/core/common/parse.cpp
  ${WAYMARK}/core/common/stats.cpp ${WAYMARK}/core/bus/bus.cpp
  ${WAYMARK}/core/record/bag_metadata.cpp ${WAYMARK}/core/record/encoder_pool.cpp
  ${WAYMARK}/core/record/mcap.cpp ${WAYMARK}/core/record/mcap_reader.cpp
  ${WAYMARK}/core/record/mcap_writer.cpp ${WAYMARK}/core/record/recover.cpp
  ${WAYMARK}/devices/arcos/messages.cpp ${WAYMARK}/devices/arcos/packet.cpp
  ${WAYMARK}/devices/arcos/robot_client.cpp ${WAYMARK}/devices/arcos/robot_model.cpp
  ${WAYMARK}/devices/scip/scip.cpp)
target_include_directories(waymark_nocv PUBLIC ${WAYMARK}/core ${WAYMARK}/devices ${WAYMARK}/tests)
target_link_libraries(waymark_nocv PUBLIC ZLIB::ZLIB PkgConfig::LZ4 PkgConfig::ZSTD
                      PkgConfig::SERIALPORT Threads::Threads)

add_executable(debugmode_test
  ${WAYMARK}/tests/core/qr_codec_test.cpp ${WAYMARK}/tests/core/bus_test.cpp
  ${WAYMARK}/tests/core/mcap_plain_test.cpp ${WAYMARK}/tests/core/cli_table_test.cpp
  ${WAYMARK}/tests/devices/arcos_test.cpp
  ${WAYMARK}/tests/devices/transport_test.cpp)
target_link_libraries(debugmode_test PRIVATE waymark_nocv gtest_main)
