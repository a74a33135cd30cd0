# The fuzzer's own tests, and the fuzzer run as a test (docs/testing.md).
# Everything here is labelled fuzz: ctest -L fuzz.
set_property(DIRECTORY PROPERTY LABELS fuzz)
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

# The tester tested: with --self-test the driver corrupts the reader's output
# of shaders that call noise, and must report, reduce and save those.
add_test(NAME FuzzSelfTest
  COMMAND shaderjit-fuzz --count 4 --seed 7 --self-test --max-reductions 1
          --out ${CMAKE_CURRENT_BINARY_DIR}/fuzz-self-test)
set_tests_properties(FuzzSelfTest PROPERTIES
  TIMEOUT 300
  PASS_REGULAR_EXPRESSION "failed: seed [0-9]+ {[^}]*}: mismatch, case in")

# --resume continues an interrupted run (FuzzResume.cmake).
add_test(NAME FuzzResume
  COMMAND ${CMAKE_COMMAND} -DFUZZ=$<TARGET_FILE:shaderjit-fuzz>
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fuzz-resume
          -P ${CMAKE_CURRENT_SOURCE_DIR}/FuzzResume.cmake)
set_tests_properties(FuzzResume PROPERTIES TIMEOUT 300)

# --jobs merges its jobs' counters into what one process reports
# (FuzzJobs.cmake).
add_test(NAME FuzzJobs
  COMMAND ${CMAKE_COMMAND} -DFUZZ=$<TARGET_FILE:shaderjit-fuzz>
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fuzz-jobs
          -P ${CMAKE_CURRENT_SOURCE_DIR}/FuzzJobs.cmake)
set_tests_properties(FuzzJobs PROPERTIES TIMEOUT 300)

# The reduced failures the fuzzer found (regressions/NNN-name.c, the case in
# the header), one test each: FuzzRegression.NNN-name, labelled
# fuzz-regression. Those listed here are open bugs and stay disabled until
# fixed; remove a name when its fix lands, so that the test guards it.
#   ctest -L fuzz-regression
#   shaderjit-fuzz --replay unittests/Fuzz/regressions --no-isolate
set(SHADERJIT_FUZZ_OPEN_REGRESSIONS)
file(GLOB SHADERJIT_FUZZ_REGRESSIONS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/regressions/*.c)
foreach(File ${SHADERJIT_FUZZ_REGRESSIONS})
  get_filename_component(Name ${File} NAME_WE)
  add_test(NAME FuzzRegression.${Name}
    COMMAND shaderjit-fuzz --replay ${File} --no-isolate)
  # A split that gives up (a loader or reader that does not verify, a value
  # missing on a skipping edge) falls back to a correct but unspecialized
  # reader: in a regression case, still a failure.
  set_tests_properties(FuzzRegression.${Name} PROPERTIES
    LABELS "fuzz;fuzz-regression" TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "does not verify;no definition on the skipping edge")
  if(Name IN_LIST SHADERJIT_FUZZ_OPEN_REGRESSIONS)
    set_tests_properties(FuzzRegression.${Name} PROPERTIES DISABLED TRUE)
  endif()
endforeach()
