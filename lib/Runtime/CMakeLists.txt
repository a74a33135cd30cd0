shaderjit_component(shaderjitRuntime
  Buffers.cpp
  Kernels.cpp
  Specializer.cpp
  Parallel.cpp)
target_link_libraries(shaderjitRuntime
  PUBLIC shaderjitJIT shaderjitTransforms shaderjitFrontend shaderjitRender TBB::tbb
  PRIVATE shaderjit_llvm)
