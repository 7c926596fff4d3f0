# The browser test of the live view (included from the top-level CMakeLists.txt):
# Debian's Chromium driven by playwright-core from npm; in make test when node,
# npm and Chromium are there (make deps).
if(VSONAR_BUILD_TESTS)
  find_program(VSONAR_NODE node)
  find_program(VSONAR_NPM npm)
  find_program(VSONAR_CHROMIUM chromium)
  if(VSONAR_NODE AND VSONAR_NPM AND VSONAR_CHROMIUM)
    add_test(NAME browser_view
      COMMAND ${PROJECT_SOURCE_DIR}/tests/browser/run.sh ${PROJECT_BINARY_DIR}/browser $<TARGET_FILE:vsonar_cli>)
    # COST: started first, so that its minute or so overlaps the rest of the suite.
    set_tests_properties(browser_view PROPERTIES TIMEOUT 300 COST 1000
      ENVIRONMENT "CHROMIUM=${VSONAR_CHROMIUM}")
  else()
    message(STATUS "vsonar: the browser test is left out (needs node, npm and chromium: make deps)")
  endif()
endif()
