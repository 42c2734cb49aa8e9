cmake_minimum_required(VERSION 3.10)
project(pole_quad)

# The build type is the caller's choice (the Makefile passes Release); not forced here.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

set(POLE_QUAD_CATKIN_DEPS
  camera_info_manager cv_bridge diagnostic_msgs diagnostic_updater dynamic_reconfigure
  geometry_msgs image_transport message_generation nav_msgs nodelet pluginlib rosbag roscpp roslib
  sensor_msgs std_msgs std_srvs tf2 tf2_geometry_msgs tf2_ros visualization_msgs)
find_package(catkin REQUIRED COMPONENTS ${POLE_QUAD_CATKIN_DEPS})
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(VISP QUIET COMPONENTS visp_core visp_me)
find_package(Boost REQUIRED COMPONENTS system filesystem program_options)
find_package(Threads REQUIRED)
# The calibration-file check (camera/calibration_file_check.h) reads YAML with the parser that
# camera_calibration_parsers uses, so that both see the same document.
find_package(yaml-cpp REQUIRED)

# Sources are collected by naming convention so that adding a component is adding a file:
#   src/core/<area>/*.cpp      -> the ROS-free core library
#   src/nodelets/*.cpp         -> the nodelet plugin library
#   src/tools/<name>.cpp       -> command-line tool <name>        (rosrun pole_quad <name>)
#   src/nodes/<name>.cpp       -> standalone node executable <name>
#   test/unit/test_<x>.cpp     -> gtest test_<x> (no ROS master; test_ros_* may use ROS libraries)
#   test/rostest/<x>.test      -> rostest; with test/rostest/<x>.cpp as its gtest node
#   bench/bench_<x>.cpp        -> Google Benchmark target bench_<x> (make bench)
# Messages and reconfigure files are listed by name so that catkin_lint can follow them.
set(POLE_QUAD_MSGS AttitudeThrustCommand.msg FilterState.msg LookAlikeEdge.msg PoleLine.msg
  PoleLines.msg)
set(POLE_QUAD_CFGS cfg/CameraDriver.cfg cfg/MikroKopterBridge.cfg
  cfg/AltitudeKf.cfg cfg/HorizontalEkf.cfg cfg/PoleController.cfg cfg/PoleTracker.cfg)
file(GLOB POLE_QUAD_FOUND_CFGS RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS cfg/*.cfg)
foreach(cfg ${POLE_QUAD_FOUND_CFGS})
  if(NOT cfg IN_LIST POLE_QUAD_CFGS)
    message(WARNING "${cfg} is not listed in POLE_QUAD_CFGS; generating it anyway")
    list(APPEND POLE_QUAD_CFGS ${cfg})
  endif()
endforeach()
file(GLOB_RECURSE POLE_QUAD_CORE_SRCS CONFIGURE_DEPENDS src/core/*.cpp)
file(GLOB POLE_QUAD_NODELET_SRCS CONFIGURE_DEPENDS src/nodelets/*.cpp)
file(GLOB POLE_QUAD_TOOL_SRCS CONFIGURE_DEPENDS src/tools/*.cpp)
file(GLOB POLE_QUAD_NODE_SRCS CONFIGURE_DEPENDS src/nodes/*.cpp)

add_message_files(FILES ${POLE_QUAD_MSGS})
generate_messages(DEPENDENCIES geometry_msgs std_msgs)
set(POLE_QUAD_GENERATED ${PROJECT_NAME}_generate_messages_cpp)
generate_dynamic_reconfigure_options(${POLE_QUAD_CFGS})
list(APPEND POLE_QUAD_GENERATED ${PROJECT_NAME}_gencfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS diagnostic_msgs dynamic_reconfigure geometry_msgs message_runtime nav_msgs
    nodelet roscpp sensor_msgs std_msgs
  DEPENDS EIGEN3 OpenCV)

# ---------------------------------------------------------------- core (no ROS)
add_library(${PROJECT_NAME}_core ${POLE_QUAD_CORE_SRCS})
target_include_directories(${PROJECT_NAME}_core PUBLIC include ${EIGEN3_INCLUDE_DIR})
# OpenCV's and ViSP's imported targets carry their include directories.
target_link_libraries(${PROJECT_NAME}_core PUBLIC ${OpenCV_LIBS} Threads::Threads)
target_link_libraries(${PROJECT_NAME}_core PRIVATE yaml-cpp)
if(VISP_FOUND)
  # ViSP's moving-edge tracker is the reference backend of the line tracker.
  target_link_libraries(${PROJECT_NAME}_core PUBLIC ${VISP_LIBRARIES})
  target_compile_definitions(${PROJECT_NAME}_core PUBLIC POLE_QUAD_HAVE_VISP=1)
endif()
# ViSP's config adds -fopenmp to every target's flags, and with it Eigen asks OpenMP for its
# thread count in each matrix product it sends to GEMM. Our matrices are far too small for Eigen
# to ever split a product across threads, so this only removes the asking. PUBLIC: every target
# that includes the core's Eigen code compiles the same Eigen.
target_compile_definitions(${PROJECT_NAME}_core PUBLIC EIGEN_DONT_PARALLELIZE)
# ---------------------------------------------------------------- MAVLink (generated, not committed)
# Only src/core/mavlink/*.cpp and the tests include the generated headers; the installed headers
# do not.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/mavlink_headers.cmake)
set(POLE_QUAD_MAVLINK_DIR ${CMAKE_CURRENT_BINARY_DIR}/mavlink_generated)
generate_mavlink_headers(${PROJECT_NAME}_mavlink_headers ${POLE_QUAD_MAVLINK_DIR})
add_dependencies(${PROJECT_NAME}_core ${PROJECT_NAME}_mavlink_headers)
# SYSTEM: the generated code's own warnings (packed members, casts) are not pole_quad's. PUBLIC
# in the build tree only, for the tests that read the wire with the generated library; the
# installed headers never include it. catkin_lint cannot see a directory made at build time.
#catkin_lint: ignore_once missing_directory external_interface_path
target_include_directories(${PROJECT_NAME}_core SYSTEM PUBLIC
  $<BUILD_INTERFACE:${POLE_QUAD_MAVLINK_DIR}>)
# Byte-wise field access: the default casts payload pointers to int64_t* and float* inside the
# packed mavlink_message_t, a misaligned load that UBSan (make sanitize) aborts on.
target_compile_definitions(${PROJECT_NAME}_core PUBLIC $<BUILD_INTERFACE:MAVLINK_ALIGNED_FIELDS=0>)

# The core must not see ROS: catkin's include directories are given to each ROS-side target
# (POLE_QUAD_ROS_INCLUDES), never globally, so a ROS header in src/core/ fails to compile.
# src/ holds the private ROS adapter headers (src/ros_adapters/), not installed.
set(POLE_QUAD_ROS_INCLUDES ${PROJECT_SOURCE_DIR}/src ${catkin_INCLUDE_DIRS})

# ---------------------------------------------------------------- ROS adapters
if(POLE_QUAD_NODELET_SRCS)
  add_library(${PROJECT_NAME}_nodelets ${POLE_QUAD_NODELET_SRCS})
  target_include_directories(${PROJECT_NAME}_nodelets PRIVATE ${POLE_QUAD_ROS_INCLUDES})
  target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_core ${catkin_LIBRARIES} ${Boost_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_nodelets ${POLE_QUAD_GENERATED})
  install(TARGETS ${PROJECT_NAME}_nodelets
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endif()

# ---------------------------------------------------------------- shells and tools
foreach(src ${POLE_QUAD_TOOL_SRCS} ${POLE_QUAD_NODE_SRCS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${POLE_QUAD_ROS_INCLUDES})
  target_link_libraries(${name} ${PROJECT_NAME}_core ${catkin_LIBRARIES} ${Boost_LIBRARIES})
  add_dependencies(${name} ${POLE_QUAD_GENERATED})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

install(TARGETS ${PROJECT_NAME}_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The sample footage that camera_file.launch plays by default (616 kB), at the same relative path.
install(DIRECTORY test/data/camera DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/test/data)
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The demo, the long flight and their reports (docs/simulators.md), and the regression-bag recorder.
install(PROGRAMS bags/record_bags.sh scripts/long_flight scripts/measure_kill_hand_back scripts/run_demo
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/demo_report scripts/long_flight_summary
  scripts/process_monitor scripts/replay_agreement scripts/approach_campaign scripts/fault_campaign
  scripts/estimator_campaign
  bags/refresh_expected_metrics DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---------------------------------------------------------------- tests (make test)
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Launch files: roslaunch-check resolves every package, node type, file and arg (with the
  # default args; vehicle.launch's ground-station nodes need ground_station:=HOST).
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch/onboard.launch)
  roslaunch_add_file_check(launch/vehicle.launch)
  roslaunch_add_file_check(launch/sim.launch)
  roslaunch_add_file_check(launch/demo.launch)
  roslaunch_add_file_check(launch/record.launch)
  roslaunch_add_file_check(launch/frames.launch)
  roslaunch_add_file_check(launch/mavlink_bridge.launch)

  file(GLOB POLE_QUAD_UNIT_TESTS CONFIGURE_DEPENDS test/unit/test_*.cpp)
  foreach(src ${POLE_QUAD_UNIT_TESTS})
    get_filename_component(name ${src} NAME_WE)
    catkin_add_gtest(${name} ${src} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} ${PROJECT_NAME}_core gtest_main)
    # test_ros_*: tests of ROS-side tools that need the ROS libraries (bags), not a master.
    if(name MATCHES "^test_ros_")
      target_include_directories(${name} PRIVATE ${POLE_QUAD_ROS_INCLUDES})
      target_link_libraries(${name} ${catkin_LIBRARIES})
      add_dependencies(${name} ${POLE_QUAD_GENERATED})
    endif()
    target_compile_definitions(${name} PRIVATE
      POLE_QUAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      POLE_QUAD_TOOL_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  endforeach()
  file(GLOB POLE_QUAD_ROSTESTS CONFIGURE_DEPENDS test/rostest/*.test)
  foreach(launch ${POLE_QUAD_ROSTESTS})
    get_filename_component(name ${launch} NAME_WE)
    if(EXISTS ${PROJECT_SOURCE_DIR}/test/rostest/${name}.cpp)
      add_rostest_gtest(rostest_${name} ${launch} test/rostest/${name}.cpp)
      target_include_directories(rostest_${name} PRIVATE ${POLE_QUAD_ROS_INCLUDES})
      target_link_libraries(rostest_${name} ${PROJECT_NAME}_core ${catkin_LIBRARIES} ${Boost_LIBRARIES})
      add_dependencies(rostest_${name} ${POLE_QUAD_GENERATED})
    else()
      add_rostest(${launch})
    endif()
  endforeach()

  # Benchmarks (make bench): Google Benchmark targets, built only on request.
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB POLE_QUAD_BENCH_SRCS CONFIGURE_DEPENDS bench/bench_*.cpp)
    add_custom_target(bench)
    foreach(src ${POLE_QUAD_BENCH_SRCS})
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} EXCLUDE_FROM_ALL ${src})
      target_link_libraries(${name} ${PROJECT_NAME}_core benchmark::benchmark)
      add_dependencies(bench ${name})
    endforeach()
  endif()
endif()

# ---------------------------------------------------------------- fuzzing (clang only)
# The libFuzzer targets of test/fuzz/ (docs/testing.md "Fuzzing") are a separate CMake project built
# with clang; `make tests` builds them and run_tests runs each for pole_quad_FUZZ_TEST_SECONDS
# from its committed seeds (one test case fuzz_<target> each). Skipped without clang++ and
# its libFuzzer runtime, and in sanitizer builds (make sanitize preloads gcc's ASan runtime,
# which cannot share a process with clang's).
if(CATKIN_ENABLE_TESTING)
  find_program(POLE_QUAD_CLANGXX NAMES clang++ clang++-14)
  file(GLOB POLE_QUAD_LIBFUZZER /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a)
  set(${PROJECT_NAME}_FUZZ_TEST_SECONDS 15 CACHE STRING "run time of each fuzz target in run_tests [s]")
  if(POLE_QUAD_CLANGXX AND POLE_QUAD_LIBFUZZER AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    include(ExternalProject)
    externalproject_add(${PROJECT_NAME}_fuzz
      SOURCE_DIR ${PROJECT_SOURCE_DIR}/test/fuzz
      BINARY_DIR ${CMAKE_CURRENT_BINARY_DIR}/fuzz
      CMAKE_ARGS -DCMAKE_CXX_COMPILER=${POLE_QUAD_CLANGXX}
        -DPOLE_QUAD_MSG_INCLUDE=${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}
      BUILD_ALWAYS ON
      INSTALL_COMMAND ""
      EXCLUDE_FROM_ALL ON)
    add_dependencies(${PROJECT_NAME}_fuzz ${POLE_QUAD_GENERATED})
    add_dependencies(tests ${PROJECT_NAME}_fuzz)
    foreach(target mikrokopter_stream_decoder mavlink_stream_parser tracker_image config_yaml bag)
      set(max_len 4096)
      if(target STREQUAL "bag")
        set(max_len 32768)
      endif()
      # One string: catkin's run_tests.py would take the --options for its own.
      catkin_run_tests_target(fuzz ${target} fuzz-${target}.xml
        COMMAND "${PROJECT_SOURCE_DIR}/test/fuzz/run_fuzz ${CMAKE_CURRENT_BINARY_DIR}/fuzz/fuzz_${target} --seeds ${PROJECT_SOURCE_DIR}/test/fuzz/corpus/${target} --work ${CMAKE_CURRENT_BINARY_DIR}/fuzz/run_${target} --seconds ${${PROJECT_NAME}_FUZZ_TEST_SECONDS} --max-len ${max_len} --seed 1 --fresh --junit ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/fuzz-${target}.xml"
        DEPENDENCIES ${PROJECT_NAME}_fuzz)
    endforeach()
  else()
    message(STATUS "${PROJECT_NAME}: fuzz targets not built (needs clang++ and libclang-rt-14-dev; "
      "not in sanitizer builds)")
  endif()
endif()
