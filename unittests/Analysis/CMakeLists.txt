# The analyses' rules are the lit suite's (test/Analysis); here the
# cross-check with LLVM's UniformityInfo, which needs a custom TTI and the
# front end.
shaderjit_unittest(AnalysisTests
  UniformityCrossCheckTest.cpp)
target_link_libraries(AnalysisTests PRIVATE
  shaderjitTransforms shaderjitAnalysis shaderjitRuntime shaderjitFrontend
  shaderjit_llvm)
