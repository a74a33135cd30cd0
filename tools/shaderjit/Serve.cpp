//===- Serve.cpp - shaderjit serve: the driver loop as a web page ---------===//
///
/// \file
/// `shaderjit serve` runs the paper's driver loop (section 2.3, Figure 4)
/// behind a small HTTP server and serves a page that drives it: click an
/// object, grab a slider (the object's shader is specialized on the
/// parameter and the loader shades the next frame), drag (the reader, or
/// the original where it measured faster, reshades), read the
/// timings. The viewer component (viewer/Viewer.h) is the server; this file
/// checks the command line, loads the scene and listens. docs/viewer.md
/// describes the protocol and the design.
///
//===----------------------------------------------------------------------===//

#include "Commands.h"

#include "Viewer.h"

#include "shaderjit/Session.h"

#include <httplib.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iostream>

namespace shaderjit {
namespace tool {

namespace fs = std::filesystem;

int runServe(const ServeOptions &O) {
  auto Sc = loadSceneOrDefault(O.ScenePath);
  if (!Sc)
    return fail(Sc.diagnostics());
  auto Shading = prepareShading(*Sc);
  if (!Shading)
    return fail(Shading.diagnostics());
  std::string Folder = !O.ShadersDir.empty() ? O.ShadersDir : Sc->Folder;
  if (!O.ShadersDir.empty()) {
    std::error_code EC;
    if (!fs::is_directory(O.ShadersDir, EC))
      return fail({Diagnostic::error("--shaders", "'" + O.ShadersDir +
                                                      "' is not a folder")});
  }
  int W = O.Width ? O.Width : Sc->Cam.Width;
  int H = O.Height ? O.Height : Sc->Cam.Height;
  if (size_t(W) * H > viewer::MaxViewerPixels || W > viewer::MaxSide ||
      H > viewer::MaxSide)
    return fail({Diagnostic::error("--width", "the viewer's largest image "
                                              "is 3840x2160 pixels")});
  std::string SceneName = O.ScenePath.empty()
                              ? "the default scene (Plate 1)"
                              : fs::path(O.ScenePath).filename().string();

  std::signal(SIGPIPE, SIG_IGN);
  KernelConfig Kernel;
  Kernel.Reassociate = O.Reassociate;
  viewer::Viewer V(Sc.take(), Shading.take(), SceneName, Folder, W, H,
                   size_t(std::max(1, O.MaxSessions)), Kernel);
  httplib::Server Svr;
  bool Loopback = viewer::isLoopbackHost(O.Host) || O.Host == "::1";
  V.install(Svr, Loopback);
  int Port = O.Port;
  if (Port == 0)
    Port = Svr.bind_to_any_port(O.Host);
  else if (!Svr.bind_to_port(O.Host, Port))
    Port = -1;
  if (Port < 0)
    return fail({Diagnostic::error(
        "--port", "cannot listen on " + O.Host + ":" + std::to_string(O.Port) +
                      " (in use, or the address is not this machine's)")});
  std::string HostPart =
      O.Host.find(':') != std::string::npos ? "[" + O.Host + "]" : O.Host;
  std::cout << "shaderjit viewer: " << SceneName << ", " << W << "x" << H
            << "\nserving on http://" << HostPart << ":" << Port << "/"
            << std::endl;
  if (!Loopback)
    std::cerr << "warning: listening on " << O.Host
              << ", not the loopback: anyone who can reach this port can use "
                 "the viewer\n";
  if (!Svr.listen_after_bind())
    return fail({Diagnostic::error("serve", "the server stopped")});
  return 0;
}

} // namespace tool
} // namespace shaderjit
