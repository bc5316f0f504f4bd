# waymark_core: algorithms over plain values. OpenCV (core, imgproc, calib3d; imgcodecs for a
# sensor_msgs/CompressedImage's JPEG or PNG), Eigen, iconv,
# yaml-cpp (every YAML file a lab hands Waymark), nlohmann/json (VDA 5050's messages), zlib, lz4 and zstd (MCAP recordings),
# libpng (a recording's lossless frames),
# Ceres (the ceiling survey's factor graph).
# No Qt, no VTK, no device I/O.
file(GLOB_RECURSE WAYMARK_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(waymark_core STATIC ${WAYMARK_CORE_SOURCES})
target_include_directories(waymark_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(waymark_core PUBLIC opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs Eigen3::Eigen
                      yaml-cpp ZLIB::ZLIB PNG::PNG PkgConfig::LZ4 PkgConfig::ZSTD Threads::Threads
                      PRIVATE nlohmann_json::nlohmann_json Ceres::ceres)
# The pixel loops (binarisation, run-length scans, sampling) need GCC's full vectoriser, which -O2
# (RelWithDebInfo's default) leaves at its "very cheap" setting. -fno-trapping-math lets it
# compute both sides of a floating-point select (a sample inside or outside the image) in one
# vector; no result changes, since Waymark never enables floating-point exceptions.
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  target_compile_options(waymark_core PRIVATE -O3 -fno-trapping-math)
endif()
