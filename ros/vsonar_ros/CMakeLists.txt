# vsonar_ros: the ROS 1 package (SPEC §6). Built two ways:
#  - from the top-level vsonar build (add_subdirectory) when ROS is found, the
#    library targets already defined; devel space in <build>/devel;
#  - in a catkin workspace against an installed vsonar (find_package(vsonar)).
cmake_minimum_required(VERSION 3.16)
project(vsonar_ros LANGUAGES CXX)

set(VSONAR_ROS_COMPONENTS roscpp nodelet image_transport sensor_msgs geometry_msgs nav_msgs
    visualization_msgs std_msgs rosgraph_msgs tf2 tf2_ros tf2_eigen)
# catkin runs Python with catkin_pkg: the system's Python, not whichever python3
# comes first on PATH (a pyenv or venv one lacks it); pluginlib's ament too.
if(NOT PYTHON_EXECUTABLE)
  find_program(VSONAR_ROS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(VSONAR_ROS_PYTHON)
    execute_process(COMMAND ${VSONAR_ROS_PYTHON} -c "import catkin_pkg"
                    RESULT_VARIABLE no_catkin_pkg OUTPUT_QUIET ERROR_QUIET)
    if(NOT no_catkin_pkg)
      set(PYTHON_EXECUTABLE ${VSONAR_ROS_PYTHON} CACHE FILEPATH "Python for catkin")
      set(Python3_EXECUTABLE ${VSONAR_ROS_PYTHON} CACHE FILEPATH "Python for ament (pluginlib)")
    endif()
  endif()
endif()
find_package(catkin QUIET COMPONENTS ${VSONAR_ROS_COMPONENTS})
set(VSONAR_ROS_MISSING "")
if(NOT catkin_FOUND)
  set(VSONAR_ROS_MISSING catkin)
else()
  foreach(c ${VSONAR_ROS_COMPONENTS})
    if(NOT ${c}_FOUND)
      list(APPEND VSONAR_ROS_MISSING ${c})
    endif()
  endforeach()
endif()
if(VSONAR_ROS_MISSING)
  message(STATUS "vsonar_ros: skipped, ROS 1 packages not found: ${VSONAR_ROS_MISSING}")
  set(VSONAR_ROS_BUILT OFF PARENT_SCOPE)
  return()
endif()
set(VSONAR_ROS_BUILT ON PARENT_SCOPE)

if(NOT TARGET vsonar::sim_io)
  find_package(vsonar REQUIRED)
endif()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES vsonar_ros
  CATKIN_DEPENDS ${VSONAR_ROS_COMPONENTS})

# Conversions + the node classes: what the executables and the nodelets share.
add_library(vsonar_ros STATIC src/conversions.cpp src/params.cpp src/sonar_node.cpp src/sim_node.cpp)
target_include_directories(vsonar_ros PUBLIC include ${catkin_INCLUDE_DIRS})
find_package(yaml-cpp REQUIRED)
target_link_libraries(vsonar_ros PUBLIC vsonar::sim_io ${catkin_LIBRARIES} PRIVATE yaml-cpp)
target_compile_features(vsonar_ros PUBLIC cxx_std_17)
set_target_properties(vsonar_ros PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(TARGET vsonar_warnings)
  target_link_libraries(vsonar_ros PRIVATE vsonar_warnings)
endif()

# ROS 1 bags as `vsonar run --input FILE.bag` (bag_input.hpp), for the command
# of the top-level build (it uses io's private decoders): rosbag_storage reads
# bags without a master. The command links this library when it is there.
find_package(rosbag_storage QUIET)
find_package(tf2_msgs QUIET)
if(rosbag_storage_FOUND AND tf2_msgs_FOUND AND TARGET vsonar_io AND DEFINED vsonar_SOURCE_DIR)
  add_library(vsonar_bag STATIC src/bag_input.cpp)
  target_include_directories(vsonar_bag PUBLIC include
    PRIVATE ${rosbag_storage_INCLUDE_DIRS} ${tf2_msgs_INCLUDE_DIRS} ${vsonar_SOURCE_DIR}/io/src)
  target_link_libraries(vsonar_bag PUBLIC vsonar_io
    PRIVATE vsonar_ros ${rosbag_storage_LIBRARIES} ${tf2_msgs_LIBRARIES})
  if(TARGET vsonar_warnings)
    target_link_libraries(vsonar_bag PRIVATE vsonar_warnings)
  endif()
  # Writes a bag of a `vsonar sim --record` recording (its test, and a bag to try).
  add_executable(recording_to_bag src/recording_to_bag_main.cpp)
  target_include_directories(recording_to_bag PRIVATE ${rosbag_storage_INCLUDE_DIRS})
  target_link_libraries(recording_to_bag PRIVATE vsonar_ros ${rosbag_storage_LIBRARIES} opencv_imgcodecs
    opencv_imgproc)
  set_target_properties(recording_to_bag PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS recording_to_bag RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(STATUS "vsonar_ros: run --input FILE.bag left out (needs librosbag-storage-dev: make deps)")
endif()

add_executable(vsonar_node src/sonar_node_main.cpp)
find_package(console_bridge REQUIRED)  # tf2's messages, throttled (sonar_node_main.cpp)
target_link_libraries(vsonar_node PRIVATE vsonar_ros console_bridge::console_bridge)
add_executable(sim_node src/sim_node_main.cpp)
target_link_libraries(sim_node PRIVATE vsonar_ros)

add_library(vsonar_ros_nodelets SHARED src/nodelets.cpp)
target_link_libraries(vsonar_ros_nodelets PRIVATE vsonar_ros)

# Where roslaunch and pluginlib look: the devel space's lib/ and lib/vsonar_ros/.
set_target_properties(vsonar_node sim_node PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
set_target_properties(vsonar_ros vsonar_ros_nodelets PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_LIB_DESTINATION}
  ARCHIVE_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_LIB_DESTINATION})

# The nodelets for pluginlib, which (Debian's, ROS 2's) finds plugins through the
# ament index: a resource naming the plugin XML, in the devel space and installed.
set(VSONAR_ROS_INDEX share/ament_index/resource_index)
file(WRITE ${CATKIN_DEVEL_PREFIX}/${VSONAR_ROS_INDEX}/packages/vsonar_ros "")
file(WRITE ${CATKIN_DEVEL_PREFIX}/${VSONAR_ROS_INDEX}/nodelet__pluginlib__plugin/vsonar_ros
     "share/vsonar_ros/nodelet_plugins.xml\n")
# (pluginlib reads the package's name from the package.xml beside the plugin XML)
configure_file(nodelet_plugins.xml ${CATKIN_DEVEL_PREFIX}/share/vsonar_ros/nodelet_plugins.xml
               COPYONLY)
configure_file(package.xml ${CATKIN_DEVEL_PREFIX}/share/vsonar_ros/package.xml COPYONLY)
install(FILES ${CATKIN_DEVEL_PREFIX}/${VSONAR_ROS_INDEX}/packages/vsonar_ros
        DESTINATION ${VSONAR_ROS_INDEX}/packages)
install(FILES ${CATKIN_DEVEL_PREFIX}/${VSONAR_ROS_INDEX}/nodelet__pluginlib__plugin/vsonar_ros
        DESTINATION ${VSONAR_ROS_INDEX}/nodelet__pluginlib__plugin)

install(TARGETS vsonar_ros vsonar_ros_nodelets
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS vsonar_node sim_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/vsonar_ros DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# config/presets links to the repository's config/: installed as the files themselves.
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION} PATTERN presets EXCLUDE)
get_filename_component(VSONAR_ROS_PRESETS ${CMAKE_CURRENT_SOURCE_DIR}/config/presets REALPATH)
if(IS_DIRECTORY ${VSONAR_ROS_PRESETS})
  install(DIRECTORY ${VSONAR_ROS_PRESETS}/
          DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config/presets)
endif()
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# rostests: each starts its own roscore (rostest), run by ctest and so by `make test`.
if(CATKIN_ENABLE_TESTING OR NOT DEFINED CATKIN_ENABLE_TESTING)
  find_package(GTest QUIET)
  if(GTest_FOUND)
    add_executable(vsonar_ros_test_node test/ros_test_node.cpp)
    target_link_libraries(vsonar_ros_test_node PRIVATE vsonar_ros GTest::gtest)
    set_target_properties(vsonar_ros_test_node PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
    add_executable(vsonar_ros_conversions_test test/conversions_test.cpp)
    target_link_libraries(vsonar_ros_conversions_test PRIVATE vsonar_ros GTest::gtest_main)
    target_compile_definitions(vsonar_ros_conversions_test
      PRIVATE VSONAR_ROS_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test")
    include(GoogleTest)
    gtest_discover_tests(vsonar_ros_conversions_test DISCOVERY_TIMEOUT 60)
    # Bags: the reader on bags written by the test, the command on a sim recording's bag.
    if(TARGET vsonar_bag AND TARGET vsonar_cli)
      add_executable(vsonar_bag_test test/bag_input_test.cpp)
      target_include_directories(vsonar_bag_test PRIVATE ${rosbag_storage_INCLUDE_DIRS})
      target_compile_definitions(vsonar_bag_test PRIVATE VSONAR_SOURCE_DIR="${vsonar_SOURCE_DIR}"
        VSONAR_DATA_DIR="${VSONAR_DATA_DIR}"
        VSONAR_CLI="$<TARGET_FILE:vsonar_cli>" RECORDING_TO_BAG="$<TARGET_FILE:recording_to_bag>")
      target_link_libraries(vsonar_bag_test PRIVATE vsonar_bag vsonar_ros ${rosbag_storage_LIBRARIES}
        nlohmann_json::nlohmann_json GTest::gtest_main)
      add_dependencies(vsonar_bag_test vsonar_cli recording_to_bag)
      gtest_discover_tests(vsonar_bag_test DISCOVERY_TIMEOUT 60)
    endif()
    foreach(t scan_truth turned_away bad_input hostile whole_loop replay)
      add_test(NAME rostest_${t}
        COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/run_rostest ${CATKIN_DEVEL_PREFIX}
                ${CMAKE_CURRENT_SOURCE_DIR}/test/${t}.test)
      # Alone: the sim tests run on simulated time and pass on a busy CPU, but
      # bad_input runs on the wall clock, and two roscores at once only slow both.
      set_tests_properties(rostest_${t} PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE)
    endforeach()
    # The launch file's arguments reach sim_node (read without starting anything).
    add_test(NAME launch_sim_mats
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/dump_launch_params ${CATKIN_DEVEL_PREFIX}
              vsonar_ros vsonar.launch sim:=true mats:=2 seed:=7 obstacles:=5 moving_robots:=1)
    set_tests_properties(launch_sim_mats PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION
      "/vsonar_sim/mats: 2\n.*/vsonar_sim/moving_robots: 1\n.*/vsonar_sim/obstacles: 5\n.*/vsonar_sim/seed: 7\n")
  endif()
endif()
