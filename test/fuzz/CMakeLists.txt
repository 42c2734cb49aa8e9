# libFuzzer targets of pole_quad (docs/testing.md "Fuzzing"): a separate CMake project because libFuzzer
# needs clang while the package builds with gcc. Built by `make fuzz` and, when clang and its
# libFuzzer runtime are installed, by the package's `tests` target (the fuzz section of the
# top-level CMakeLists.txt). Our code (the core areas the targets reach and the harnesses) is
# compiled with -fsanitize=fuzzer,address,undefined; the ROS and system libraries (cv_bridge,
# rosbag_storage, camera_calibration_parsers, yaml-cpp) are the Debian builds, uninstrumented,
# so libFuzzer sees no coverage inside them (ASan still checks the memory they get from malloc).
#   POLE_QUAD_ROOT         the package's source directory (default: two levels up)
#   POLE_QUAD_MSG_INCLUDE  a directory holding the generated pole_quad/*.h message headers
#                          (a catkin workspace's devel/include), needed by the bag target
cmake_minimum_required(VERSION 3.10)
project(pole_quad_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()
get_filename_component(_root "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(POLE_QUAD_ROOT "${_root}" CACHE PATH "pole_quad source directory")
set(POLE_QUAD_MSG_INCLUDE "" CACHE PATH "directory with the generated pole_quad message headers")
# No build type: -O1 -g below, and assertions (Eigen's index checks included) stay on.
set(FUZZ_SANITIZERS "-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer")
set(CMAKE_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${FUZZ_SANITIZERS}")
add_compile_options(-Wall -Wextra -O1 -g)

find_package(Threads REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(Boost REQUIRED COMPONENTS filesystem system)
find_package(VISP QUIET COMPONENTS visp_core visp_me)
# ViSP's config adds -fopenmp to the flags; clang's OpenMP runtime is not installed and our
# code has no OpenMP pragmas (ViSP's shared libraries bring their own libgomp).
string(REPLACE "-fopenmp" "" CMAKE_CXX_FLAGS "${CMAKE_CXX_FLAGS}")

# The ROS libraries come from Debian's /usr (no catkin environment needed).
foreach(lib cv_bridge rosbag_storage roscpp_serialization rostime cpp_common console_bridge
            roslz4 camera_calibration_parsers yaml-cpp)
  string(MAKE_C_IDENTIFIER ${lib} var)
  find_library(FUZZ_LIB_${var} NAMES ${lib} ${lib}.0.7)
  if(NOT FUZZ_LIB_${var})
    message(FATAL_ERROR "fuzz: library ${lib} not found (scripts/install_deps)")
  endif()
endforeach()

# The core areas the targets reach, instrumented for coverage (only these: a short build).
file(GLOB FUZZ_CORE_SRCS CONFIGURE_DEPENDS
  ${POLE_QUAD_ROOT}/src/core/geometry/*.cpp ${POLE_QUAD_ROOT}/src/core/vision/*.cpp
  ${POLE_QUAD_ROOT}/src/core/mikrokopter/*.cpp ${POLE_QUAD_ROOT}/src/core/estimation/*.cpp
  ${POLE_QUAD_ROOT}/src/core/camera/pixel_conversion.cpp
  ${POLE_QUAD_ROOT}/src/core/camera/calibration_file_check.cpp
  ${POLE_QUAD_ROOT}/src/core/evaluation/replay_config.cpp ${POLE_QUAD_ROOT}/src/core/bag/*.cpp
  ${POLE_QUAD_ROOT}/src/core/params/param_table.cpp ${POLE_QUAD_ROOT}/src/core/params/param_yaml.cpp
  ${POLE_QUAD_ROOT}/src/core/params/node_settings.cpp)
add_library(fuzz_core STATIC ${FUZZ_CORE_SRCS})
target_compile_options(fuzz_core PRIVATE -fsanitize=fuzzer-no-link)
target_include_directories(fuzz_core PUBLIC ${POLE_QUAD_ROOT}/include ${EIGEN3_INCLUDE_DIR})
# The harnesses also reach the private adapter headers (src/ros_adapters/).
target_include_directories(fuzz_core PUBLIC ${POLE_QUAD_ROOT}/src)
target_link_libraries(fuzz_core PUBLIC ${OpenCV_LIBS} Threads::Threads ${FUZZ_LIB_yaml_cpp})
if(VISP_FOUND)
  target_link_libraries(fuzz_core PUBLIC ${VISP_LIBRARIES})
  target_compile_definitions(fuzz_core PUBLIC POLE_QUAD_HAVE_VISP=1)
endif()

# fuzz_target(<name> <libraries...>): test/fuzz/<name>.cpp linked with libFuzzer's main.
function(fuzz_target name)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} fuzz_core ${ARGN})
  if(POLE_QUAD_MSG_INCLUDE)
    target_include_directories(${name} PRIVATE ${POLE_QUAD_MSG_INCLUDE})
  endif()
endfunction()

fuzz_target(fuzz_mikrokopter_stream_decoder)

# The MAVLink codec needs the C headers mavgen generates, as the package does, in this build tree.
include(${POLE_QUAD_ROOT}/cmake/mavlink_headers.cmake)
set(FUZZ_MAVLINK_DIR ${CMAKE_CURRENT_BINARY_DIR}/mavlink_generated)
generate_mavlink_headers(fuzz_mavlink_headers ${FUZZ_MAVLINK_DIR})
add_library(fuzz_mavlink STATIC ${POLE_QUAD_ROOT}/src/core/mavlink/codec.cpp)
add_dependencies(fuzz_mavlink fuzz_mavlink_headers)
target_compile_options(fuzz_mavlink PRIVATE -fsanitize=fuzzer-no-link)
target_include_directories(fuzz_mavlink SYSTEM PRIVATE ${FUZZ_MAVLINK_DIR})
# Byte-wise field access, as in the package: the default casts are misaligned loads for UBSan.
target_compile_definitions(fuzz_mavlink PRIVATE MAVLINK_ALIGNED_FIELDS=0)
target_link_libraries(fuzz_mavlink PUBLIC fuzz_core)
fuzz_target(fuzz_mavlink_stream_parser fuzz_mavlink)
fuzz_target(fuzz_tracker_image ${FUZZ_LIB_cv_bridge} ${FUZZ_LIB_roscpp_serialization}
  ${FUZZ_LIB_rostime} ${FUZZ_LIB_cpp_common})
fuzz_target(fuzz_config_yaml ${FUZZ_LIB_camera_calibration_parsers} ${FUZZ_LIB_yaml_cpp}
  ${FUZZ_LIB_roscpp_serialization} ${FUZZ_LIB_rostime} ${FUZZ_LIB_cpp_common})

# The bag target needs the generated pole_quad message headers, and rosbag/bag.h pulls in
# pluginlib and class_loader, which Debian installs one directory deeper.
set(FUZZ_ROS_NESTED_INCLUDES)
foreach(dir xmlrpcpp pluginlib class_loader ament_index_cpp rcpputils rcutils)
  if(IS_DIRECTORY /usr/include/${dir})
    list(APPEND FUZZ_ROS_NESTED_INCLUDES /usr/include/${dir})
  endif()
endforeach()
set(FUZZ_BAG_LIBS ${FUZZ_LIB_rosbag_storage} ${FUZZ_LIB_roscpp_serialization} ${FUZZ_LIB_rostime}
  ${FUZZ_LIB_cpp_common} ${FUZZ_LIB_console_bridge} ${FUZZ_LIB_roslz4} Boost::filesystem)
if(POLE_QUAD_MSG_INCLUDE)
  fuzz_target(fuzz_bag ${FUZZ_BAG_LIBS})
  target_include_directories(fuzz_bag PRIVATE ${FUZZ_ROS_NESTED_INCLUDES})
  # Seed writer for corpus_bag/ (make fuzz-seeds): an ordinary program, no libFuzzer.
  add_executable(make_bag_seeds ${CMAKE_CURRENT_SOURCE_DIR}/make_bag_seeds.cpp)
  target_include_directories(make_bag_seeds PRIVATE ${POLE_QUAD_MSG_INCLUDE} ${FUZZ_ROS_NESTED_INCLUDES})
  target_link_libraries(make_bag_seeds ${FUZZ_BAG_LIBS})
else()
  message(WARNING "fuzz: POLE_QUAD_MSG_INCLUDE not set, fuzz_bag not built")
endif()
