// Load a scene, specialize the floor's shader on one parameter, and reshade
// it as a slider would: the loader shades the first frame, the reader (or
// the original, where the session measures it faster) every change.
#include <shaderjit/Image.h>
#include <shaderjit/Session.h>

#include <cstdio>

int main() {
  using namespace shaderjit;
  Scene S = defaultScene();
  auto G = renderGBuffer(S);
  auto Objects = prepareShading(S);
  if (!G || !Objects)
    return std::fprintf(stderr, "%s%s", G.message().c_str(),
                        Objects.message().c_str()),
           1;
  Engine E;
  Session Sn(E, *G, *Objects);
  Sn.renderAll();
  Sn.selectObject("floor");
  Sn.selectParams({"amplitude"});
  Sn.waitForSpecialization();
  for (double A : {12.0, 9.0, 6.0}) {
    Sn.setValue("amplitude", A);
    std::printf("amplitude %g: %s in %.3f ms\n", A,
                frameSourceName(Sn.lastFrame().Source),
                Sn.lastFrame().ShadeSeconds * 1e3);
  }
  return writeImage("embedded.png", Sn.image()) ? 0 : 1;
}
