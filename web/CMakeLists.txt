# The live web view of `vsonar run --serve` / `vsonar sim --serve` (included from
# the top-level CMakeLists.txt before the command). cpp-httplib from Debian
# (libcpp-httplib-dev); without it the command is built without --serve.
set(VSONAR_HAVE_WEB OFF)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET cpp-httplib)
endif()
if(NOT HTTPLIB_FOUND)
  message(STATUS "vsonar: the live web view (--serve) is left out (needs libcpp-httplib-dev: make deps)")
  return()
endif()
find_package(Threads REQUIRED)

# The page, embedded: no files to install or find at run time.
file(READ ${PROJECT_SOURCE_DIR}/web/page/view.html VSONAR_VIEW_PAGE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/page/view.html)
configure_file(${PROJECT_SOURCE_DIR}/web/page/view_page.cpp.in
  ${PROJECT_BINARY_DIR}/generated/view_page.cpp @ONLY)

add_library(vsonar_web STATIC web/src/live_view.cpp ${PROJECT_BINARY_DIR}/generated/view_page.cpp)
target_include_directories(vsonar_web PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/web/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/io/src)  # io's private helpers (JSON), as sim_io uses them
target_link_libraries(vsonar_web PUBLIC vsonar_io
  PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs
  Threads::Threads vsonar_warnings)
set(VSONAR_HAVE_WEB ON)

