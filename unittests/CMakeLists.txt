include(GoogleTest)

# shaderjit_unittest(Name sources...) builds one GoogleTest binary.
function(shaderjit_unittest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SHADERJIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SHADERJIT_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    SHADERJIT_TOOL="$<TARGET_FILE:shaderjit-tool>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(Render)
add_subdirectory(Frontend)
add_subdirectory(Analysis)
add_subdirectory(Transforms)
add_subdirectory(JIT)
add_subdirectory(Runtime)
add_subdirectory(Tool)
