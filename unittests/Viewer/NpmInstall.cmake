# Installs the viewer tests' npm packages (package-lock.json, exactly) into
# DEST, once per lockfile: the ctest fixture `Viewer.npm` runs it.
# Run as: cmake -DNPM=... -DSRC=... -DDEST=... -P NpmInstall.cmake
file(MAKE_DIRECTORY ${DEST})
foreach(F package.json package-lock.json)
  file(COPY_FILE ${SRC}/${F} ${DEST}/${F} ONLY_IF_DIFFERENT)
endforeach()
set(Stamp ${DEST}/node_modules/.shaderjit-lock)
if(EXISTS ${Stamp})
  file(READ ${Stamp} Have)
  file(READ ${SRC}/package-lock.json Want)
  if(Have STREQUAL Want)
    message(STATUS "npm packages are up to date in ${DEST}/node_modules")
    return()
  endif()
endif()
execute_process(COMMAND ${NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${DEST} RESULT_VARIABLE Result)
if(NOT Result EQUAL 0)
  message(FATAL_ERROR "`npm ci` failed in ${DEST} (is the npm registry reachable?)")
endif()
file(COPY_FILE ${SRC}/package-lock.json ${Stamp})
