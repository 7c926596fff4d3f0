cmake_minimum_required(VERSION 3.16)
project(vsonar VERSION 0.2.0 DESCRIPTION "Visual sonar: camera-only obstacle sensing" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VSONAR_BUILD_IO "Build vsonar_io (YAML config, images, .tm files) and the vsonar command" ON)
option(VSONAR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VSONAR_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(VSONAR_WERROR "Treat the important warnings as errors" ON)
# Static libraries unless asked otherwise. Said here, as a cache entry, because
# catkin (ros/) would otherwise define it ON for the whole build.
option(BUILD_SHARED_LIBS "Build shared libraries" OFF)
option(VSONAR_BUILD_ROS "Build the ROS 1 package ros/vsonar_ros when ROS is found" ON)
option(VSONAR_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (clang; make fuzz)" OFF)
option(VSONAR_BUILD_PYTHON "Build the Python module (pybind11) when pybind11 and Python are found" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Warnings for our own targets only (PRIVATE), errors on the ones that hide bugs.
add_library(vsonar_warnings INTERFACE)
target_compile_options(vsonar_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual)
# -Wmaybe-uninitialized stays a warning: GCC 12 reports false positives in
# Eigen and libstdc++ containers at -O2.
if(VSONAR_WERROR)
  target_compile_options(vsonar_warnings INTERFACE -Werror=return-type -Werror=uninitialized
                         -Wno-error=maybe-uninitialized -Werror=unused-result -Werror=format
                         -Werror=shadow -Werror=unused-variable -Werror=sign-compare)
endif()

# --- core: Eigen and the standard library only -------------------------------
add_library(vsonar
  src/behavior.cpp
  src/camera.cpp
  src/color_table.cpp
  src/config.cpp
  src/evaluation.cpp
  src/image.cpp
  src/labels.cpp
  src/objects.cpp
  src/radial_model.cpp
  src/odometry.cpp
  src/scan_lines.cpp
  src/sonar.cpp
  src/training.cpp
  src/vision.cpp)
add_library(vsonar::vsonar ALIAS vsonar)
target_compile_features(vsonar PUBLIC cxx_std_17)
target_include_directories(vsonar PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vsonar PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:vsonar_warnings>)
set_target_properties(vsonar PROPERTIES POSITION_INDEPENDENT_CODE ON)
set(vsonar_install_targets vsonar)

# --- sim: analytic scenes, ray-cast rendering, ground truth (core + Boost) --
add_library(vsonar_sim sim/src/arena.cpp sim/src/closed_loop.cpp sim/src/hard_scene.cpp
  sim/src/raycast.cpp
  sim/src/render.cpp sim/src/scene.cpp)
add_library(vsonar::sim ALIAS vsonar_sim)
target_include_directories(vsonar_sim PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sim/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Boost.Geometry (headers only, used inside sim/src) for polygons.
find_package(Boost 1.71 REQUIRED)
target_link_libraries(vsonar_sim PUBLIC vsonar
  PRIVATE $<BUILD_INTERFACE:Boost::headers> $<BUILD_INTERFACE:vsonar_warnings>)
set_target_properties(vsonar_sim PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sim)
list(APPEND vsonar_install_targets vsonar_sim)

# --- io: YAML, OpenCV, file formats ------------------------------------------
if(VSONAR_BUILD_IO)
  find_package(yaml-cpp REQUIRED)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(PNG REQUIRED)
  find_package(JPEG REQUIRED)

  add_library(vsonar_io
    io/src/config_io.cpp
    io/src/dataset_io.cpp
    io/src/file_util.cpp
    io/src/image_decode.cpp
    io/src/image_io.cpp
    io/src/run_io.cpp
    io/src/stream_io.cpp
    io/src/tm_file.cpp
    io/src/vision_io.cpp)
  add_library(vsonar::io ALIAS vsonar_io)
  target_include_directories(vsonar_io PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/io/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # yaml-cpp and OpenCV stay out of the public headers.
  target_link_libraries(vsonar_io PUBLIC vsonar
    PRIVATE yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
    nlohmann_json::nlohmann_json PNG::PNG JPEG::JPEG
    $<BUILD_INTERFACE:vsonar_warnings>)
  set_target_properties(vsonar_io PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME io)
  list(APPEND vsonar_install_targets vsonar_io)

  # --- sim_io: the simulator's files (world files, its pictures, video and
  # recordings), so that io does not depend on the simulator -----------------
  add_library(vsonar_sim_io sim_io/src/outputs.cpp sim_io/src/world_io.cpp)
  add_library(vsonar::sim_io ALIAS vsonar_sim_io)
  target_include_directories(vsonar_sim_io PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sim_io/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/io/src)  # io's private helpers (OpenCV images, JSON, YAML)
  target_link_libraries(vsonar_sim_io PUBLIC vsonar_io vsonar_sim
    PRIVATE yaml-cpp opencv_core opencv_imgproc opencv_videoio nlohmann_json::nlohmann_json
    $<BUILD_INTERFACE:vsonar_warnings>)
  set_target_properties(vsonar_sim_io PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME sim_io)
  list(APPEND vsonar_install_targets vsonar_sim_io)

  include(web/CMakeLists.txt)

  add_executable(vsonar_cli
    tools/main.cpp
    tools/cli_parse.cpp
    tools/command.cpp
    tools/train_main.cpp
    tools/train_mask_main.cpp
    tools/classify_main.cpp
    tools/dataset_main.cpp
    tools/detect_main.cpp
    tools/eval_main.cpp
    tools/print_config_main.cpp
    tools/run_main.cpp
    tools/serve.cpp
    tools/sim_main.cpp)
  set_target_properties(vsonar_cli PROPERTIES OUTPUT_NAME vsonar)
  target_compile_definitions(vsonar_cli PRIVATE VSONAR_VERSION="${PROJECT_VERSION}"
    VSONAR_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  target_link_libraries(vsonar_cli PRIVATE vsonar_sim_io CLI11::CLI11 opencv_core vsonar_warnings)
  if(VSONAR_HAVE_WEB)
    target_link_libraries(vsonar_cli PRIVATE vsonar_web)
    target_compile_definitions(vsonar_cli PRIVATE VSONAR_WITH_WEB=1)
  endif()
  list(APPEND vsonar_install_targets vsonar_cli)

  # Makes the example scene of examples/data (kept in git; rerun to regenerate).
  add_executable(vsonar_example_scene examples/data/make_example_scene.cpp)
  target_compile_definitions(vsonar_example_scene PRIVATE VSONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(vsonar_example_scene PRIVATE vsonar_sim_io vsonar_warnings)
endif()

# --- tests -------------------------------------------------------------------
if(VSONAR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(Threads REQUIRED)
  include(GoogleTest)
  set(VSONAR_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
      "Folder of real robot images used by tests that skip when it is absent")

  add_executable(vsonar_core_tests
    src/behavior_test.cpp
    src/camera_test.cpp
    src/color_table_test.cpp
    src/config_test.cpp
    src/evaluation_test.cpp
    src/image_test.cpp
    src/labels_test.cpp
    src/objects_test.cpp
    src/odometry_test.cpp
    src/radial_model_test.cpp
    src/scan_lines_test.cpp
    src/training_test.cpp)
  target_link_libraries(vsonar_core_tests PRIVATE vsonar GTest::gtest_main vsonar_warnings)
  gtest_discover_tests(vsonar_core_tests DISCOVERY_TIMEOUT 60)

  if(VSONAR_BUILD_IO)
    add_executable(vsonar_io_tests
      io/src/config_io_test.cpp
      io/src/file_util_test.cpp
      io/src/image_io_test.cpp
      io/src/run_io_test.cpp
      io/src/stream_io_test.cpp
      io/src/tm_file_test.cpp)
    target_compile_definitions(vsonar_io_tests PRIVATE
      VSONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VSONAR_DATA_DIR="${VSONAR_DATA_DIR}")
    target_link_libraries(vsonar_io_tests PRIVATE vsonar_io GTest::gtest_main
                          opencv_core opencv_imgcodecs ZLIB::ZLIB vsonar_warnings)
    gtest_discover_tests(vsonar_io_tests DISCOVERY_TIMEOUT 60)

    add_executable(vsonar_vision_tests tests/vision_test.cpp tests/sonar_test.cpp)
    target_compile_definitions(vsonar_vision_tests PRIVATE VSONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(vsonar_vision_tests PRIVATE vsonar_sim_io GTest::gtest_main
                          vsonar_warnings)
    gtest_discover_tests(vsonar_vision_tests DISCOVERY_TIMEOUT 60)

    add_executable(vsonar_sim_tests tests/sim_test.cpp tests/render_test.cpp tests/eval_test.cpp)
    target_compile_definitions(vsonar_sim_tests PRIVATE VSONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(vsonar_sim_tests PRIVATE vsonar_sim_io GTest::gtest_main
                          vsonar_warnings)
    gtest_discover_tests(vsonar_sim_tests DISCOVERY_TIMEOUT 60)

    add_executable(vsonar_alloc_tests tests/alloc_test.cpp)
    target_compile_definitions(vsonar_alloc_tests PRIVATE VSONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(vsonar_alloc_tests PRIVATE vsonar_sim_io GTest::gtest_main
                          vsonar_warnings)
    gtest_discover_tests(vsonar_alloc_tests DISCOVERY_TIMEOUT 60)

    add_executable(vsonar_tools_tests tools/cli_parse_test.cpp tools/cli_parse.cpp)
    target_link_libraries(vsonar_tools_tests PRIVATE vsonar_io GTest::gtest_main vsonar_warnings)
    gtest_discover_tests(vsonar_tools_tests DISCOVERY_TIMEOUT 60)

    add_executable(vsonar_cli_tests tests/cli_test.cpp tests/eval_cli_test.cpp)
    target_compile_definitions(vsonar_cli_tests PRIVATE
      VSONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VSONAR_DATA_DIR="${VSONAR_DATA_DIR}"
      VSONAR_CLI="$<TARGET_FILE:vsonar_cli>")
    target_link_libraries(vsonar_cli_tests PRIVATE vsonar_io GTest::gtest_main
                          nlohmann_json::nlohmann_json vsonar_warnings)
    add_dependencies(vsonar_cli_tests vsonar_cli)
    gtest_discover_tests(vsonar_cli_tests DISCOVERY_TIMEOUT 60)

    if(TARGET vsonar_web)
      add_executable(vsonar_web_tests web/src/live_view_test.cpp)
      target_compile_definitions(vsonar_web_tests PRIVATE
        VSONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VSONAR_DATA_DIR="${VSONAR_DATA_DIR}")
      target_link_libraries(vsonar_web_tests PRIVATE vsonar_web GTest::gtest_main vsonar_warnings)
      gtest_discover_tests(vsonar_web_tests DISCOVERY_TIMEOUT 60)
    endif()

    add_executable(vsonar_run_tests tests/run_test.cpp)
    target_compile_definitions(vsonar_run_tests PRIVATE
      VSONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VSONAR_DATA_DIR="${VSONAR_DATA_DIR}"
      VSONAR_CLI="$<TARGET_FILE:vsonar_cli>")
    target_link_libraries(vsonar_run_tests PRIVATE vsonar_sim_io GTest::gtest_main
                          nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs
                          opencv_videoio Threads::Threads vsonar_warnings)
    add_dependencies(vsonar_run_tests vsonar_cli)
    gtest_discover_tests(vsonar_run_tests DISCOVERY_TIMEOUT 60)
  endif()
endif()

# --- benchmarks --------------------------------------------------------------
if(VSONAR_BUILD_FUZZ AND VSONAR_BUILD_IO)
  include(fuzz/CMakeLists.txt)
endif()

if(VSONAR_BUILD_BENCH AND VSONAR_BUILD_IO)
  find_package(benchmark REQUIRED)
  add_executable(vsonar_bench bench/bench_main.cpp bench/bench_frames.cpp
    bench/color_table_bench.cpp bench/model_bench.cpp bench/pipeline_bench.cpp bench/sim_bench.cpp)
  target_compile_definitions(vsonar_bench PRIVATE VSONAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(vsonar_bench PRIVATE vsonar_sim_io benchmark::benchmark opencv_core
                        opencv_imgproc vsonar_warnings)
endif()

# --- the live view in a real browser (tests/browser) --------------------------
if(VSONAR_HAVE_WEB)
  include(tests/browser/CMakeLists.txt)
endif()

# --- Python module: `import vsonar` (python/), built when pybind11 is found ---
if(VSONAR_BUILD_PYTHON AND VSONAR_BUILD_IO)
  include(python/CMakeLists.txt)
endif()

# --- ROS 1 package: built when ROS is found, skipped with a note when not ---
if(VSONAR_BUILD_ROS AND VSONAR_BUILD_IO)
  add_subdirectory(ros/vsonar_ros)
endif()
# `vsonar run --input FILE.bag`: when the ROS package built its bag reader. Only
# the libraries the command uses are linked in (rosbag_storage, tf2; not roscpp).
if(TARGET vsonar_bag AND TARGET vsonar_cli)
  target_link_libraries(vsonar_cli PRIVATE vsonar_bag)
  target_compile_definitions(vsonar_cli PRIVATE VSONAR_WITH_BAG=1)
  target_link_options(vsonar_cli PRIVATE LINKER:--as-needed)
endif()

# --- install + CMake package -------------------------------------------------
install(TARGETS ${vsonar_install_targets} EXPORT vsonarTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/vsonar DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY sim/include/vsonar DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(VSONAR_BUILD_IO)
  install(DIRECTORY io/include/vsonar DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY sim_io/include/vsonar DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/vsonar/config)
endif()
install(EXPORT vsonarTargets NAMESPACE vsonar:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vsonar)
set(VSONAR_WITH_IO ${VSONAR_BUILD_IO})
configure_package_config_file(cmake/vsonarConfig.cmake.in
  ${PROJECT_BINARY_DIR}/vsonarConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vsonar)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vsonarConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vsonarConfig.cmake ${PROJECT_BINARY_DIR}/vsonarConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vsonar)
