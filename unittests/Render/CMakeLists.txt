shaderjit_unittest(RenderTests
  GBufferTest.cpp
  SceneTest.cpp
  GeometricRendererTest.cpp
  ImageIOTest.cpp
  MeshImportTest.cpp
  SurfaceCoordsTest.cpp
  InputFileTest.cpp
  PlaneTest.cpp)
# The image tests write foreign EXRs with OpenImageIO directly.
target_link_libraries(RenderTests PRIVATE shaderjitRender shaderjit_oiio)
