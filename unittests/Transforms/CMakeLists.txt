shaderjit_unittest(TransformsTests
  CacheLayoutTest.cpp
  ReassociateTest.cpp
  SplitShaderTest.cpp)
target_include_directories(TransformsTests PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/../Analysis)
target_link_libraries(TransformsTests PRIVATE
  shaderjitTransforms shaderjitAnalysis shaderjitRuntime shaderjit_llvm)
