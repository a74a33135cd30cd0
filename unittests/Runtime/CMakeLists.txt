shaderjit_unittest(RuntimeTests
  BitExactTest.cpp
  EngineTest.cpp
  SessionTest.cpp
  SafetyTest.cpp
  MathKernelTest.cpp
  ReaderContractTest.cpp
  TextureTest.cpp)
target_link_libraries(RuntimeTests PRIVATE shaderjitSession shaderjitRuntime shaderjitRender
  shaderjitMathNative TBB::tbb)
# The native references in MathKernelTest round as the shaders do.
target_compile_options(RuntimeTests PRIVATE -ffp-contract=off)
