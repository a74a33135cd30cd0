shaderjit_unittest(JITTests
  AllowListTest.cpp
  PhongReferenceTest.cpp
  PixelStripsTest.cpp
  SharedDivisorsTest.cpp)
target_link_libraries(JITTests PRIVATE shaderjitRuntime shaderjit_llvm)
