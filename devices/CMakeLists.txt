# waymark_devices: everything that touches the outside world (files, cameras, serial, MQTT,
# other decoders). No Qt.
file(GLOB_RECURSE WAYMARK_DEVICES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(waymark_devices STATIC ${WAYMARK_DEVICES_SOURCES})
target_include_directories(waymark_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(waymark_devices PUBLIC waymark_core opencv_imgcodecs opencv_videoio
                      PRIVATE PkgConfig::ZBAR ZXing::ZXing PkgConfig::QRENCODE PkgConfig::SERIALPORT
                      nlohmann_json::nlohmann_json
                      PkgConfig::MOSQUITTO)
# The simulator's per-pixel loops want the full vectoriser (see core/CMakeLists.txt).
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  target_compile_options(waymark_devices PRIVATE -O3)
endif()
