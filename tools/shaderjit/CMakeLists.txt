add_executable(shaderjit-tool
  main.cpp
  Common.cpp
  InfoCheck.cpp
  Render.cpp
  Specialize.cpp
  Demo.cpp
  Verify.cpp)
set_target_properties(shaderjit-tool PROPERTIES OUTPUT_NAME shaderjit)
target_link_libraries(shaderjit-tool PRIVATE shaderjit::shaderjit CLI11::CLI11)
set_target_properties(shaderjit-tool PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS shaderjit-tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
