shaderjit_unittest(ToolTests
  ToolTest.cpp)
add_dependencies(ToolTests shaderjit-tool)
