# Installs the build tree into a prefix, builds docs/examples/embed against
# the installed package with find_package(shaderjit), and runs it.
# cmake -DBUILD_DIR=... -DEXAMPLE_DIR=... -DWORK_DIR=... -P TestEmbedding.cmake
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK_DIR}
    RESULT_VARIABLE Result OUTPUT_VARIABLE Out ERROR_VARIABLE Err)
  if(NOT Result EQUAL 0)
    message(FATAL_ERROR "failed: ${ARGN}\n${Out}\n${Err}")
  endif()
  message("${Out}")
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${WORK_DIR}/build -G Ninja
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/embed)
if(NOT EXISTS ${WORK_DIR}/embedded.png)
  message(FATAL_ERROR "the example wrote no image")
endif()
