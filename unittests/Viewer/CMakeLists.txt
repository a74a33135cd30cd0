# The viewer's tests (docs/viewer.md): HTTP-level tests of `shaderjit serve`
# (http, and load: four sessions at once and a fuzzer), an end-to-end test
# in headless Chromium (e2e) and drags at 1920x1080 over the loopback and an
# emulated link (drag), all in Node.js. The npm
# packages (playwright-core, pngjs; package-lock.json) are installed into the
# build tree by the fixture Viewer.npm. The browser test skips (exit 77) only
# where no Chromium is installed; scripts/setup.sh installs it.
# The viewer component's own rules, in C++: the shader folder's path rules
# and the frame encoder (tools/shaderjit/viewer).
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
shaderjit_unittest(ViewerTests CatalogTest.cpp FramesTest.cpp)
target_link_libraries(ViewerTests PRIVATE shaderjitViewer PkgConfig::TURBOJPEG)

find_program(NODE_EXECUTABLE node)
find_program(NPM_EXECUTABLE npm)
set(VIEWER_CHROMIUM /usr/bin/chromium CACHE FILEPATH
  "Chromium for the viewer's browser test")

if(NOT NODE_EXECUTABLE OR NOT NPM_EXECUTABLE)
  message(STATUS "node or npm not found: the viewer tests will be skipped")
  foreach(T Viewer.http Viewer.e2e Viewer.drag Viewer.load)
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
foreach(T http e2e drag load)
  add_test(NAME Viewer.${T}
    COMMAND ${NODE_EXECUTABLE} --test-reporter=spec ${CMAKE_CURRENT_SOURCE_DIR}/${T}.test.js
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(Viewer.${T} PROPERTIES
    ENVIRONMENT "${VIEWER_TEST_ENV}" SKIP_RETURN_CODE 77 TIMEOUT 600)
endforeach()
# Only the browser tests need the packages. The drags report their rates,
# so they run alone.
set_tests_properties(Viewer.e2e Viewer.drag Viewer.load PROPERTIES FIXTURES_REQUIRED ViewerNpm)
set_tests_properties(Viewer.drag PROPERTIES RUN_SERIAL ON)
