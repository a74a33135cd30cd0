# shaderjit-fuzz: random shaders and differential testing of the specializer
# (docs/testing.md). The generator, the differential check and the reducer
# are a static library so that unittests/Fuzz can test them; everything uses
# the public shared library and its headers only.
add_library(shaderjitFuzz STATIC
  ShaderGenerator.cpp
  Differential.cpp
  Reducer.cpp)
target_include_directories(shaderjitFuzz PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shaderjitFuzz PUBLIC shaderjit::shaderjit)

add_executable(shaderjit-fuzz main.cpp)
target_link_libraries(shaderjit-fuzz PRIVATE shaderjitFuzz CLI11::CLI11)
