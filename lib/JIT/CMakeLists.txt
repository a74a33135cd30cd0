shaderjit_component(shaderjitJIT
  JITEngine.cpp
  KernelBuilder.cpp
  PixelStrips.cpp
  SharedDivisors.cpp)
target_link_libraries(shaderjitJIT PUBLIC shaderjitSupport PRIVATE shaderjit_llvm)
