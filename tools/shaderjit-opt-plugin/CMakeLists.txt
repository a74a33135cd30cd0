# shaderjit's analyses and passes as a plugin for LLVM's opt (the lit suite,
# test/, runs them so; docs/testing.md). opt links libLLVM.so: the plugin
# links no LLVM of its own and leaves every LLVM symbol for the loading
# process to bind, so its analysis keys and option registry are opt's. The
# component archives it takes objects from are position-independent
# (CMAKE_POSITION_INDEPENDENT_CODE); their own link dependencies (libLLVM,
# clang) are not wanted here, hence the archives by file.
add_library(shaderjit-opt-plugin MODULE Plugin.cpp)
add_dependencies(shaderjit-opt-plugin shaderjitJIT shaderjitTransforms
  shaderjitAnalysis)
target_include_directories(shaderjit-opt-plugin PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(shaderjit-opt-plugin PRIVATE shaderjit_llvm_headers
  $<TARGET_FILE:shaderjitJIT> $<TARGET_FILE:shaderjitTransforms>
  $<TARGET_FILE:shaderjitAnalysis>)
set_target_properties(shaderjit-opt-plugin PROPERTIES PREFIX "")
