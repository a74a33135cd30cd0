shaderjit_unittest(BenchTests
  BenchTest.cpp)
target_link_libraries(BenchTests PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(BenchTests shaderjit-tool)
