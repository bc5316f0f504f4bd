cmake_minimum_required(VERSION 3.18)
# C is needed: Debian's VTK config looks for MPI's C component.
project(waymark VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(WAYMARK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WAYMARK_TSAN "Build with ThreadSanitizer (scripts/waymark-dev tsan)" OFF)
option(WAYMARK_BUILD_TESTS "Build the test suite" ON)
option(WAYMARK_FUZZ "Build the libFuzzer targets only (clang; ASan + UBSan); see tests/fuzz" OFF)

# Parameter-table rows leave trailing ParamInfo fields (choices) at their defaults on purpose.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
# A Status (or anything else [[nodiscard]]) that is dropped does not build: each is handled, or
# dropped with static_cast<void> and the reason beside it.
add_compile_options(-Werror=unused-result)
if(WAYMARK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WAYMARK_FUZZ needs clang (CXX=clang++)")
  endif()
  # Every library is instrumented for coverage; the targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Debian's hardening flags (dpkg-buildflags, hardening=+all): fortified libc calls, the stack
# protector, format checks, full RELRO with immediate binding. Only the hardening flags are taken:
# the optimisation and debug flags stay this build's own. Not with the sanitizers or the fuzzers,
# whose run-times replace what fortify checks.
option(WAYMARK_HARDEN "Build with Debian's hardening flags (dpkg-buildflags)" ON)
find_program(DPKG_BUILDFLAGS dpkg-buildflags)
if(WAYMARK_HARDEN AND DPKG_BUILDFLAGS AND NOT WAYMARK_SANITIZE AND NOT WAYMARK_TSAN AND NOT WAYMARK_FUZZ)
  foreach(kind CPPFLAGS CXXFLAGS LDFLAGS)
    execute_process(COMMAND ${CMAKE_COMMAND} -E env DEB_BUILD_MAINT_OPTIONS=hardening=+all
                            ${DPKG_BUILDFLAGS} --get ${kind}
                    OUTPUT_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE)
    separate_arguments(flags UNIX_COMMAND "${flags}")
    foreach(f ${flags})
      if(kind STREQUAL LDFLAGS AND f MATCHES "^-Wl,-z,")
        add_link_options(${f})
      elseif(f MATCHES "^-D_FORTIFY_SOURCE" AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
        add_compile_options(${f})
      elseif(f MATCHES "^-(fstack-protector|fstack-clash-protection|fcf-protection|Wformat|Werror=format-security)")
        add_compile_options(${f})
      endif()
    endforeach()
  endforeach()
endif()
if(WAYMARK_SANITIZE)
  # With libstdc++'s assertions: bounds on operator[], front()/back() of an empty container, …
  # (the ABI-compatible part of its debug mode; -D_GLIBCXX_DEBUG itself changes std::vector's
  # layout, which OpenCV's InputArray, compiled without it, would misread).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WAYMARK_TSAN)
  if(WAYMARK_SANITIZE)
    message(FATAL_ERROR "WAYMARK_TSAN and WAYMARK_SANITIZE cannot be combined")
  endif()
  # (-Wno-tsan: Boost.Asio's fenced blocks use atomic_thread_fence, which TSan does not model;
  # the handlers it runs are ordered by its own mutexes, which TSan sees.)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -O1 -g -Wno-tsan)
  add_link_options(-fsanitize=thread)
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)  # a recording's lossless frames (core/record/png_encoder.cpp)
find_package(PkgConfig REQUIRED)
# JSON text: VDA 5050's messages (core/fleet), the Foxglove protocol (app).
find_package(nlohmann_json 3 REQUIRED)
# Recording: MCAP chunk compression.
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
# The ceiling survey's factor graph (core/survey): Ceres, with SuiteSparse.
find_package(Ceres 2 REQUIRED)

add_subdirectory(core)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio)
pkg_check_modules(ZBAR REQUIRED IMPORTED_TARGET zbar)
pkg_check_modules(QRENCODE REQUIRED IMPORTED_TARGET libqrencode)
pkg_check_modules(SERIALPORT REQUIRED IMPORTED_TARGET libserialport)
# The fleet's MQTT (VDA 5050): libmosquitto.
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
find_package(ZXing REQUIRED)
add_subdirectory(devices)
if(WAYMARK_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
find_package(Qt5 5.15 REQUIRED COMPONENTS Widgets Charts Test)
# X11, XInput 2 and XTest: the console's E-STOP keys on their own thread, the soak's key presses.
find_package(X11 REQUIRED)
if(NOT X11_Xi_FOUND OR NOT X11_XTest_FOUND)
  message(FATAL_ERROR "libxi-dev and libxtst-dev are needed (scripts/packages.txt)")
endif()
add_subdirectory(widgets)
add_subdirectory(app)
add_subdirectory(packaging)

if(WAYMARK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
