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

} // namespace shaderjit

#endif // SHADERJIT_SESSION_H
