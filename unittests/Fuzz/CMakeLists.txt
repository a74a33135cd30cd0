# The fuzzer's own tests, and the fuzzer run as a test (docs/testing.md).
shaderjit_unittest(FuzzTests
  FuzzTest.cpp)
target_link_libraries(FuzzTests PRIVATE shaderjitFuzz)

# 200 generated shaders through the differential driver, fixed seeds
# (docs/testing.md; the long mode is shaderjit-fuzz --count 10000).
add_test(NAME FuzzDifferential
  COMMAND shaderjit-fuzz --count 200 --seed 1 --width 48 --height 36
          --sets 2 --readers 2 --reduce-seconds 120
          --out ${CMAKE_CURRENT_BINARY_DIR}/fuzz-out)
set_tests_properties(FuzzDifferential PROPERTIES
  LABELS fuzz TIMEOUT 900
  PASS_REGULAR_EXPRESSION "200 passed, 0 failed")

# The reduced failures the fuzzer found, one shader per file with its case in
# the header. Disabled until they are fixed: run it with
#   ctest -L fuzz-regression   (after removing DISABLED, or)
#   shaderjit-fuzz --replay unittests/Fuzz/regressions
add_test(NAME FuzzRegressions
  COMMAND shaderjit-fuzz --replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
set_tests_properties(FuzzRegressions PROPERTIES
  LABELS "fuzz;fuzz-regression" DISABLED TRUE)
