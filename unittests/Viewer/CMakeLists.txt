# The viewer's tests (docs/viewer.md): HTTP-level tests of `shaderjit serve`
# and an end-to-end test in headless Chromium, both in Node.js. The npm
# packages (playwright-core, pngjs; package-lock.json) are installed into the
# build tree by the fixture Viewer.npm. The browser test skips (exit 77) only
# where no Chromium is installed; scripts/setup.sh installs it.
find_program(NODE_EXECUTABLE node)
find_program(NPM_EXECUTABLE npm)
set(VIEWER_CHROMIUM /usr/bin/chromium CACHE FILEPATH
  "Chromium for the viewer's browser test")

if(NOT NODE_EXECUTABLE OR NOT NPM_EXECUTABLE)
  message(STATUS "node or npm not found: the viewer tests will be skipped")
  foreach(T Viewer.http Viewer.e2e)
    add_test(NAME ${T} COMMAND sh -c "echo 'SKIPPED: node and npm are needed'; exit 77")
    set_tests_properties(${T} PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
  return()
endif()

set(VIEWER_NODE_DIR ${CMAKE_CURRENT_BINARY_DIR}/npm)
add_test(NAME Viewer.npm COMMAND ${CMAKE_COMMAND}
  -DNPM=${NPM_EXECUTABLE} -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DDEST=${VIEWER_NODE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/NpmInstall.cmake)
set_tests_properties(Viewer.npm PROPERTIES FIXTURES_SETUP ViewerNpm TIMEOUT 300)

set(VIEWER_TEST_ENV
  "SHADERJIT_TOOL=$<TARGET_FILE:shaderjit-tool>"
  "SHADERJIT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "SHADERJIT_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache"
  "NODE_PATH=${VIEWER_NODE_DIR}/node_modules"
  "CHROMIUM=${VIEWER_CHROMIUM}")
foreach(T http e2e)
  add_test(NAME Viewer.${T}
    COMMAND ${NODE_EXECUTABLE} --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/${T}.test.js
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(Viewer.${T} PROPERTIES
    ENVIRONMENT "${VIEWER_TEST_ENV}" SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()
# Only the browser test needs the packages.
set_tests_properties(Viewer.e2e PROPERTIES FIXTURES_REQUIRED ViewerNpm)
