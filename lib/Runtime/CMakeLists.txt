shaderjit_component(shaderjitRuntime
  Buffers.cpp
  Kernels.cpp
  Parallel.cpp)
target_link_libraries(shaderjitRuntime
  PUBLIC shaderjitJIT shaderjitFrontend shaderjitRender TBB::tbb
  PRIVATE shaderjit_llvm)
