cmake_minimum_required(VERSION 3.20)
project(shaderjit VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(SHADERJIT_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SHADERJIT_LIBFUZZER "Build the libFuzzer target (needs clang)" OFF)
if(SHADERJIT_SANITIZE)
  # -fsanitize=function checks a signature word in front of every function
  # called through a pointer; JIT'd kernels have none.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined
    $<$<CXX_COMPILER_ID:Clang>:-fno-sanitize=function>)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(ShaderjitDependencies)

include(GNUInstallDirs)
add_subdirectory(lib)
add_subdirectory(tools/shaderjit)
if(SHADERJIT_LIBFUZZER)
  add_subdirectory(tools/frontend-fuzzer)
endif()
add_subdirectory(tools/shaderjit-fuzz)
add_subdirectory(tools/shaderjit-ulp)
add_subdirectory(tools/shaderjit-opt-plugin)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(unittests)
  add_subdirectory(test)
endif()
