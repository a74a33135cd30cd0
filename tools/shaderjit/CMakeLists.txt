add_executable(shaderjit-tool
  main.cpp
  Common.cpp
  InfoCheck.cpp
  Render.cpp
  Specialize.cpp
  Demo.cpp
  Verify.cpp
  Bench.cpp)
set_target_properties(shaderjit-tool PROPERTIES OUTPUT_NAME shaderjit)
target_link_libraries(shaderjit-tool PRIVATE shaderjit::shaderjit CLI11::CLI11)
# shaderjit bench: the traffic floor runs on the kernels' thread pool.
target_link_libraries(shaderjit-tool PRIVATE TBB::tbb)
# shaderjit bench: JSON output, and where bench/plot.py lives.
target_link_libraries(shaderjit-tool PRIVATE nlohmann_json::nlohmann_json)
set_source_files_properties(Bench.cpp PROPERTIES COMPILE_DEFINITIONS
  SHADERJIT_BENCH_DIR="${PROJECT_SOURCE_DIR}/bench")
# The shipped scenes that --scene names (`textured`).
set_source_files_properties(Common.cpp PROPERTIES COMPILE_DEFINITIONS
  SHADERJIT_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
# shaderjit serve: the viewer component (viewer/).
add_subdirectory(viewer)
target_sources(shaderjit-tool PRIVATE Serve.cpp)
target_link_libraries(shaderjit-tool PRIVATE shaderjitViewer)
set_target_properties(shaderjit-tool PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS shaderjit-tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
