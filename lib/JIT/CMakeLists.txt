shaderjit_component(shaderjitJIT
  JITEngine.cpp
  KernelBuilder.cpp)
target_link_libraries(shaderjitJIT PRIVATE shaderjit_llvm)
