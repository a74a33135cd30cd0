shaderjit_unittest(AnalysisTests
  DependenceAnalysisTest.cpp
  CachingAnalysisTest.cpp
  UniformityCrossCheckTest.cpp)
target_link_libraries(AnalysisTests PRIVATE
  shaderjitTransforms shaderjitAnalysis shaderjitRuntime shaderjitFrontend
  shaderjit_llvm)
