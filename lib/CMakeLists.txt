# Each folder is one component library; `shaderjit` is all of them.
function(shaderjit_component name)
  add_library(${name} STATIC ${ARGN})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()

add_subdirectory(Render)
add_subdirectory(Frontend)
add_subdirectory(Analysis)
add_subdirectory(Transforms)
add_subdirectory(JIT)
add_subdirectory(Runtime)
add_subdirectory(Session)

add_library(shaderjit INTERFACE)
target_link_libraries(shaderjit INTERFACE
  shaderjitSession shaderjitRuntime shaderjitJIT shaderjitTransforms
  shaderjitAnalysis shaderjitFrontend shaderjitRender)
