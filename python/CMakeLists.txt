# The Python module `vsonar` (included from the top-level CMakeLists.txt).
# Built for Debian's Python (/usr/bin/python3, whose python3-numpy and
# python3-pytest the Makefile installs) unless Python_EXECUTABLE says otherwise;
# skipped with a note when pybind11 or the Python headers are missing.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.7 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "vsonar: the Python module is skipped (needs pybind11-dev and python3-dev: make deps)")
  file(REMOVE ${PROJECT_BINARY_DIR}/python/python_executable.txt)  # make install: nothing to copy
  return()
endif()

# NO_EXTRAS: no LTO (a serial link step and a warning on 2 cores) and no strip.
pybind11_add_module(vsonar_python NO_EXTRAS python/vsonar_py.cpp)
set_target_properties(vsonar_python PROPERTIES OUTPUT_NAME vsonar
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_compile_definitions(vsonar_python PRIVATE VSONAR_VERSION="${PROJECT_VERSION}"
  VSONAR_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  VSONAR_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/vsonar/config")
target_link_libraries(vsonar_python PRIVATE vsonar_io vsonar_warnings)

# Where Debian's Python looks for modules under the prefix: /usr/local/lib/python3.X/dist-packages,
# /usr/lib/python3/dist-packages for /usr; other Pythons say site-packages.
if(NOT VSONAR_PYTHON_INSTALL_DIR)
  if(NOT Python_EXECUTABLE MATCHES "^/usr/bin/")
    set(VSONAR_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages")
  elseif(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
    set(VSONAR_PYTHON_INSTALL_DIR "lib/python3/dist-packages")
  else()
    set(VSONAR_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages")
  endif()
endif()
install(TARGETS vsonar_python LIBRARY DESTINATION ${VSONAR_PYTHON_INSTALL_DIR})
# For make install: the interpreter the module is for.
file(WRITE ${PROJECT_BINARY_DIR}/python/python_executable.txt "${Python_EXECUTABLE}\n")
message(STATUS "vsonar: the Python module for ${Python_EXECUTABLE} (installs to ${VSONAR_PYTHON_INSTALL_DIR})")

if(VSONAR_BUILD_TESTS)
  add_test(NAME python_tests
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python_tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;VSONAR_SOURCE_DIR=${PROJECT_SOURCE_DIR};VSONAR_CLI=$<TARGET_FILE:vsonar_cli>"
    TIMEOUT 300)
endif()
