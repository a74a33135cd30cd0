//===- Catalog.h - The shaders the viewer's page may open -------*- C++ -*-===//
///
/// \file
/// The shipped shaders and the *.c files directly in one folder, named by
/// ids ("shipped:NAME", "file:NAME.c"). A file name is a plain name (no
/// `..`, no `/`, no absolute path, no hidden file) and its real path,
/// symlinks resolved, must be a regular file directly in the folder's.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_VIEWER_CATALOG_H
#define SHADERJIT_VIEWER_CATALOG_H

#include "Http.h"

#include "shaderjit/Shader.h"

#include <filesystem>
#include <memory>
#include <string>

namespace shaderjit {
namespace viewer {

class ShaderCatalog {
public:
  /// Folder may be empty (no files; the shipped shaders only).
  explicit ShaderCatalog(const std::string &Folder);
  /// The folder's real path; empty when there is none.
  const std::filesystem::path &folder() const { return Root; }

  /// Choices as {id, label}: "shipped:NAME", then "file:NAME.c".
  json list() const;

  /// Compiles the shader an id names; on bad input an HttpError (400 for a
  /// malformed id or name, 403 for a file that leads out of the folder, 404
  /// for one that is not there, 413 for one over 1 MiB), on a shader that
  /// does not compile the diagnostics. Label is set to the shader's label.
  Result<std::shared_ptr<const Shader>> load(const std::string &Id,
                                             std::string &Label) const;

  /// Empty when Name is a plain file name ending in .c; else why not.
  static std::string checkName(const std::string &Name);

private:
  std::filesystem::path Root;

  /// The canonical path of Root/Name when it is a regular file whose real
  /// location is directly in Root (a symlink may not lead out); else empty.
  std::filesystem::path resolve(const std::string &Name) const;
};

} // namespace viewer
} // namespace shaderjit

#endif
