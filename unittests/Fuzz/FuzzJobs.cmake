# --jobs splits the seeds over processes and merges their counters: the
# summary must be the one a single process gives for the same seeds.
#   cmake -DFUZZ=path/to/shaderjit-fuzz -DOUT=dir -P FuzzJobs.cmake
file(REMOVE_RECURSE ${OUT})
set(Common --seed 31 --count 7 --width 32 --height 24 --sets 1 --readers 1)

foreach(Jobs 1 3)
  execute_process(COMMAND ${FUZZ} ${Common} --jobs ${Jobs} --out ${OUT}/j${Jobs}
    RESULT_VARIABLE Rc OUTPUT_VARIABLE Out ERROR_VARIABLE Err)
  message("--jobs ${Jobs}:\n${Out}${Err}")
  if(NOT Rc EQUAL 0)
    message(FATAL_ERROR "--jobs ${Jobs} failed with status ${Rc}")
  endif()
  # The counters, without the timings.
  string(REGEX MATCHALL
    "(shaderjit-fuzz: seeds [0-9.]+|shaders: [^\n]*|parameter sets: [^\n]*|per-pixel cache: [^\n]*|pixel comparisons: [^\n]*|[0-9]+ passed, [0-9]+ failed)"
    Counters${Jobs} "${Out}")
endforeach()
if(NOT Counters1 STREQUAL Counters3)
  message(FATAL_ERROR "the merged counters differ:\n  one process: "
                      "${Counters1}\n  three jobs:  ${Counters3}")
endif()
list(LENGTH Counters1 N)
if(NOT N EQUAL 6 OR NOT Counters1 MATCHES "fuzz: seeds 31\\.\\.37;.*7 passed, 0 failed")
  message(FATAL_ERROR "unexpected summary: ${Counters1}")
endif()
