# The lit suite: IR tests of the analyses and the split, run by LLVM's opt
# with shaderjit's plugin (tools/shaderjit-opt-plugin) and checked by
# FileCheck (docs/testing.md). Debian: opt in llvm-19, FileCheck and lit in
# llvm-19-tools.
find_package(Python3 COMPONENTS Interpreter)
find_program(SHADERJIT_OPT opt PATHS ${LLVM_TOOLS_BINARY_DIR} NO_DEFAULT_PATH)
find_program(SHADERJIT_FILECHECK FileCheck PATHS ${LLVM_TOOLS_BINARY_DIR}
  NO_DEFAULT_PATH)
find_file(SHADERJIT_LIT lit.py PATHS ${SHADERJIT_LLVM_ROOT}/build/utils/lit
  NO_DEFAULT_PATH)
if(NOT Python3_Interpreter_FOUND OR NOT SHADERJIT_OPT OR
   NOT SHADERJIT_FILECHECK OR NOT SHADERJIT_LIT)
  message(STATUS "lit suite: python3, opt, FileCheck or lit not found "
    "(Debian: llvm-19-tools); skipping it")
  return()
endif()
if(SHADERJIT_SANITIZE)
  # The instrumented plugin cannot load into Debian's uninstrumented opt.
  message(STATUS "lit suite: runs in the build without sanitizers")
  return()
endif()

configure_file(lit.site.cfg.py.in lit.site.cfg.py.in @ONLY)
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/lit.site.cfg.py
  INPUT ${CMAKE_CURRENT_BINARY_DIR}/lit.site.cfg.py.in)
add_test(NAME lit
  COMMAND ${Python3_EXECUTABLE} ${SHADERJIT_LIT} -sv ${CMAKE_CURRENT_BINARY_DIR})
