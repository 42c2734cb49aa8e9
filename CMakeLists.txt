cmake_minimum_required(VERSION 3.10)
project(pole_quad)

# The build type is the caller's choice (the Makefile passes Release); not forced here.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

set(POLE_QUAD_CATKIN_DEPS
  roscpp nodelet pluginlib dynamic_reconfigure std_msgs std_srvs sensor_msgs geometry_msgs nav_msgs
  diagnostic_msgs diagnostic_updater tf2 tf2_ros tf2_geometry_msgs cv_bridge image_transport
  camera_info_manager rosbag message_generation)
find_package(catkin REQUIRED COMPONENTS ${POLE_QUAD_CATKIN_DEPS})
find_package(Eigen3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(VISP QUIET COMPONENTS visp_core visp_me)
find_package(Boost REQUIRED COMPONENTS system filesystem program_options)
find_package(Threads REQUIRED)

# Sources are collected by naming convention so that adding a component is adding a file:
#   src/core/<area>/*.cpp      -> the ROS-free core library
#   src/nodelets/*.cpp         -> the nodelet plugin library
#   src/tools/<name>.cpp       -> command-line tool <name>        (rosrun pole_quad <name>)
#   src/nodes/<name>.cpp       -> standalone node executable <name>
#   test/unit/test_<x>.cpp     -> gtest test_<x> (no ROS master)
#   test/rostest/<x>.test      -> rostest; with test/rostest/<x>.cpp as its gtest node
#   bench/bench_<x>.cpp        -> Google Benchmark target bench_<x> (make bench)
file(GLOB POLE_QUAD_MSGS RELATIVE ${PROJECT_SOURCE_DIR}/msg CONFIGURE_DEPENDS msg/*.msg)
file(GLOB POLE_QUAD_CFGS CONFIGURE_DEPENDS cfg/*.cfg)
file(GLOB_RECURSE POLE_QUAD_CORE_SRCS CONFIGURE_DEPENDS src/core/*.cpp)
file(GLOB POLE_QUAD_NODELET_SRCS CONFIGURE_DEPENDS src/nodelets/*.cpp)
file(GLOB POLE_QUAD_TOOL_SRCS CONFIGURE_DEPENDS src/tools/*.cpp)
file(GLOB POLE_QUAD_NODE_SRCS CONFIGURE_DEPENDS src/nodes/*.cpp)

add_message_files(FILES ${POLE_QUAD_MSGS})
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
set(POLE_QUAD_GENERATED ${PROJECT_NAME}_generate_messages_cpp)
if(POLE_QUAD_CFGS)
  generate_dynamic_reconfigure_options(${POLE_QUAD_CFGS})
  list(APPEND POLE_QUAD_GENERATED ${PROJECT_NAME}_gencfg)
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pole_quad_core
  CATKIN_DEPENDS message_runtime roscpp nodelet std_msgs sensor_msgs geometry_msgs nav_msgs
  DEPENDS EIGEN3 OpenCV)

# ---------------------------------------------------------------- core (no ROS)
add_library(pole_quad_core ${POLE_QUAD_CORE_SRCS})
target_include_directories(pole_quad_core PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_include_directories(pole_quad_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pole_quad_core PUBLIC ${OpenCV_LIBS} Threads::Threads)
if(VISP_FOUND)
  # ViSP's moving-edge tracker is the reference backend of the line tracker.
  target_include_directories(pole_quad_core SYSTEM PUBLIC ${VISP_INCLUDE_DIRS})
  target_link_libraries(pole_quad_core PUBLIC ${VISP_LIBRARIES})
  target_compile_definitions(pole_quad_core PUBLIC POLE_QUAD_HAVE_VISP=1)
endif()
# The core must not see ROS: it is compiled without catkin's include directories.

include_directories(include ${catkin_INCLUDE_DIRS})

# ---------------------------------------------------------------- ROS adapters
if(POLE_QUAD_NODELET_SRCS)
  add_library(pole_quad_nodelets ${POLE_QUAD_NODELET_SRCS})
  target_link_libraries(pole_quad_nodelets pole_quad_core ${catkin_LIBRARIES} ${Boost_LIBRARIES})
  add_dependencies(pole_quad_nodelets ${POLE_QUAD_GENERATED})
  install(TARGETS pole_quad_nodelets
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endif()

# ---------------------------------------------------------------- shells and tools
foreach(src ${POLE_QUAD_TOOL_SRCS} ${POLE_QUAD_NODE_SRCS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} pole_quad_core ${catkin_LIBRARIES} ${Boost_LIBRARIES})
  add_dependencies(${name} ${POLE_QUAD_GENERATED})
  install(TARGETS ${name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

install(TARGETS pole_quad_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
file(GLOB POLE_QUAD_SCRIPTS CONFIGURE_DEPENDS scripts/*.py)
if(POLE_QUAD_SCRIPTS)
  catkin_install_python(PROGRAMS ${POLE_QUAD_SCRIPTS}
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

# ---------------------------------------------------------------- benchmarks (make bench)
find_package(benchmark QUIET)
if(benchmark_FOUND)
  file(GLOB POLE_QUAD_BENCH_SRCS CONFIGURE_DEPENDS bench/bench_*.cpp)
  add_custom_target(bench)
  foreach(src ${POLE_QUAD_BENCH_SRCS})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} EXCLUDE_FROM_ALL ${src})
    target_link_libraries(${name} pole_quad_core benchmark::benchmark)
    add_dependencies(bench ${name})
  endforeach()
endif()

# ---------------------------------------------------------------- tests (make test)
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB POLE_QUAD_UNIT_TESTS CONFIGURE_DEPENDS test/unit/test_*.cpp)
  foreach(src ${POLE_QUAD_UNIT_TESTS})
    get_filename_component(name ${src} NAME_WE)
    catkin_add_gtest(${name} ${src} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} pole_quad_core gtest_main)
    target_compile_definitions(${name} PRIVATE
      POLE_QUAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      POLE_QUAD_TOOL_DIR="${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
  endforeach()
  file(GLOB POLE_QUAD_ROSTESTS CONFIGURE_DEPENDS test/rostest/*.test)
  foreach(launch ${POLE_QUAD_ROSTESTS})
    get_filename_component(name ${launch} NAME_WE)
    if(EXISTS ${PROJECT_SOURCE_DIR}/test/rostest/${name}.cpp)
      add_rostest_gtest(rostest_${name} ${launch} test/rostest/${name}.cpp)
      target_link_libraries(rostest_${name} pole_quad_core ${catkin_LIBRARIES} ${Boost_LIBRARIES})
      add_dependencies(rostest_${name} ${POLE_QUAD_GENERATED})
    else()
      add_rostest(${launch})
    endif()
  endforeach()
endif()
