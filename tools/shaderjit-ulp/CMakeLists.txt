# shaderjit-ulp: the accuracy of the math library (lib/Runtime/include/
# shaderjit_math.h, shaderjit_trig.h) against MPFR; docs/math.md.
# MPFR and GMP ship no CMake configuration: found by hand, and the tool (with
# its test, unittests/Math) is skipped without them.
find_path(MPFR_INCLUDE_DIR mpfr.h)
find_library(MPFR_LIBRARY mpfr)
find_library(GMP_LIBRARY gmp)
if(NOT MPFR_INCLUDE_DIR OR NOT MPFR_LIBRARY OR NOT GMP_LIBRARY)
  message(STATUS "shaderjit-ulp: MPFR/GMP not found (Debian: libmpfr-dev); "
    "skipping the math accuracy tool and its test")
  return()
endif()
find_package(Threads REQUIRED)

set(SHADERJIT_RUNTIME_INCLUDE ${PROJECT_SOURCE_DIR}/lib/Runtime/include)
add_executable(shaderjit-ulp main.cpp Library.c)
target_include_directories(shaderjit-ulp PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR} ${SHADERJIT_RUNTIME_INCLUDE} ${MPFR_INCLUDE_DIR})
target_link_libraries(shaderjit-ulp PRIVATE
  ${MPFR_LIBRARY} ${GMP_LIBRARY} Threads::Threads m)
# The library as the shaders compile it: IEEE operations only, no
# contraction into fused multiply-adds (GCC contracts by default).
set_source_files_properties(Library.c PROPERTIES
  COMPILE_OPTIONS "-O2;-ffp-contract=off;-fno-fast-math")
set_target_properties(shaderjit-ulp PROPERTIES C_STANDARD 99)

# The functions measured (unittests/Math makes a test of each): exp, log,
# pow, and each trigonometric function that shaderjit_trig.h defines
# (sj_<name>); CMake re-reads the header when it changes.
set(ulp_functions exp log pow)
set(trig_header ${SHADERJIT_RUNTIME_INCLUDE}/shaderjit_trig.h)
if(EXISTS ${trig_header})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${trig_header})
  file(READ ${trig_header} trig_text)
  set(trig_defs SJ_ULP_HAVE_TRIG)
  foreach(fn sin cos tan asin acos atan atan2)
    if(trig_text MATCHES "[^A-Za-z0-9_]sj_${fn}[ \t]*\\(")
      string(TOUPPER ${fn} FN)
      list(APPEND trig_defs SJ_ULP_HAVE_${FN})
      list(APPEND ulp_functions ${fn})
    endif()
  endforeach()
  set_property(SOURCE Library.c APPEND PROPERTY COMPILE_DEFINITIONS ${trig_defs})
endif()
set_property(GLOBAL PROPERTY SHADERJIT_ULP_FUNCTIONS ${ulp_functions})
