# An interrupted long run continues from its state file (--resume): a worker
# tests the first two seeds and leaves its state, as a killed supervisor
# would; the resumed run must start after them and report all four shaders.
#   cmake -DFUZZ=path/to/shaderjit-fuzz -DOUT=dir -P FuzzResume.cmake
set(State ${OUT}/.state-interrupted)
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(Common --seed 11 --width 32 --height 24 --sets 1 --readers 1 --out ${OUT})

execute_process(COMMAND ${FUZZ} ${Common} --count 2 --worker ${State}
  RESULT_VARIABLE Rc)
if(NOT Rc EQUAL 0 OR NOT EXISTS ${State})
  message(FATAL_ERROR "the worker failed (${Rc}) or left no state")
endif()

execute_process(COMMAND ${FUZZ} ${Common} --count 4 --resume ${State}
  RESULT_VARIABLE Rc OUTPUT_VARIABLE Out ERROR_VARIABLE Err)
message("${Out}${Err}")
if(NOT Rc EQUAL 0)
  message(FATAL_ERROR "the resumed run failed with status ${Rc}")
endif()
foreach(Expected "resuming at seed 13 after 2 shaders"
                 "seeds 11\\.\\.14," "shaders: 4 " "4 passed, 0 failed")
  if(NOT Out MATCHES "${Expected}")
    message(FATAL_ERROR "the resumed run's output lacks '${Expected}'")
  endif()
endforeach()
