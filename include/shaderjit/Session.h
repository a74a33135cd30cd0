//===- shaderjit/Session.h - Shading scenes and the driver loop -*- C++ -*-===//
///
/// \file
/// Shading a scene's objects from a G-buffer: resolving each object's shader
/// and parameter values, and running the unspecialized path over every
/// object (what `shaderjit render` does).
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_SESSION_H
#define SHADERJIT_SESSION_H

#include "shaderjit/Diagnostic.h"
#include "shaderjit/Engine.h"
#include "shaderjit/Image.h"
#include "shaderjit/Scene.h"
#include "shaderjit/Shader.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace shaderjit {

/// One object's shader and the values of its control parameters.
struct ObjectShading {
  std::string Name;
  std::shared_ptr<const Shader> Program;
  std::vector<double> Params;
};

/// Compiles a scene's shader reference: a shipped shader's name, or a path
/// resolved against the scene's folder.
Result<std::shared_ptr<const Shader>> loadSceneShader(const Scene &S,
                                                      const std::string &Ref);

/// Compiles every object's shader (once per distinct shader) and resolves
/// its parameter values: the shader's defaults, then the scene's values,
/// then Overrides of the form OBJECT.PARAM=VALUE. Unknown objects or
/// parameters are errors naming them.
Result<std::vector<ObjectShading>>
prepareShading(const Scene &S, const std::vector<std::string> &Overrides = {});

/// Shades every object of G with the unspecialized shader. Progress, when
/// given, is called before each object with its index and name.
Result<Image> shadeOriginal(
    const GBuffer &G, const std::vector<ObjectShading> &Objects,
    const KernelConfig &Config = {},
    const std::function<void(size_t, const std::string &)> &Progress = {});

struct SessionOptions {
  KernelConfig Kernel;
  /// Compile specializations on a background thread; until one is ready,
  /// the unspecialized shader serves every update.
  bool Asynchronous = true;
};

/// Which kernel shaded a frame.
enum class FrameSource {
  /// The unspecialized shader: no parameter set selected, or its
  /// specialization still compiling.
  Original,
  /// The cache loader, which shades the first frame after a selection (and
  /// after a change outside the set).
  Loader,
  /// The cache reader.
  Reader,
  /// The unspecialized shader, timed against the reader on the first
  /// updates after the loader.
  Measuring,
  /// The unspecialized shader, because it measured faster on this object
  /// than the reader.
  OriginalFaster,
};

/// A short name: "original", "loader", "reader", "measuring" or
/// "original-faster" (the viewer's protocol uses it).
const char *frameSourceName(FrameSource S);

/// What produced the last image update, and how long it took.
struct FrameStats {
  FrameSource Source = FrameSource::Original;
  /// True when the specialization shaded the frame (loader or reader).
  bool Specialized = false;
  bool RanLoader = false;
  double LoaderSeconds = 0;
  /// The shading's time: the reader's, the original shader's, or on a
  /// loader frame the loader's.
  double ShadeSeconds = 0;
  unsigned BytesPerPixel = 0;
  size_t Pixels = 0;
  /// The reader's and the original shader's mean times on this object
  /// since the specialization was ready (0 until measured): what the
  /// session's choice between them rests on.
  double ReaderSeconds = 0, OriginalSeconds = 0;
  /// True once the session has chosen between them for this selection
  /// (Source is then Reader or OriginalFaster on every update).
  bool Chosen = false;
};

/// The paper's driver loop (Figure 4) as an API: load a G-buffer, select an
/// object, select a parameter set (the loader shades the next frame), set
/// values (the reader updates; a change outside the set re-runs the loader),
/// read the image. The first updates after the loader also time the
/// unspecialized shader, and the session keeps whichever of the two is
/// faster on this object: specializing never makes a slider slower.
/// A session is used from one thread; sessions share an Engine.
class Session {
public:
  Session(Engine &E, GBuffer G, std::vector<ObjectShading> Objects,
          SessionOptions Options = {});
  ~Session();
  Session(const Session &) = delete;
  Session &operator=(const Session &) = delete;

  /// Shades every object with the unspecialized shader.
  Status renderAll();
  const Image &image() const;
  const GBuffer &gbuffer() const;
  const std::vector<ObjectShading> &objects() const;

  Status selectObject(size_t Index);
  Status selectObject(const std::string &Name);
  size_t selectedObject() const;
  /// The object under pixel (I, J), or -1.
  int objectAt(int I, int J) const;

  /// Starts specializing the selected object's shader on Params.
  Status selectParams(const std::vector<std::string> &Params);
  const std::vector<std::string> &selectedParams() const;
  /// Blocks until the selected specialization is compiled.
  Status waitForSpecialization();
  bool specializationReady() const;
  /// The current specialization, or null while none is ready.
  std::shared_ptr<const Specialization> specialization() const;

  /// Sets control parameters of the selected object and reshades it.
  Status setValues(const std::vector<std::pair<std::string, double>> &Values);
  Status setValue(const std::string &Param, double Value);
  /// Restores the selected object's parameters to the values it had when
  /// the session began (the scene's).
  Status resetValues();
  /// Reshades the selected object with its current values.
  Status reshade();

  const FrameStats &lastFrame() const;

private:
  struct Impl;
  std::unique_ptr<Impl> P;
};

} // namespace shaderjit

#endif // SHADERJIT_SESSION_H
