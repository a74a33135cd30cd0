shaderjit_unittest(FrontendTests
  FrontendTest.cpp
  DialectTest.cpp)
target_link_libraries(FrontendTests PRIVATE shaderjitFrontend shaderjit_llvm)
