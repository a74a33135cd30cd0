//===- Catalog.cpp - The shaders the viewer's page may open ---------------===//

#include "Catalog.h"

#include "shaderjit/InputFile.h"

#include <algorithm>
#include <cctype>

namespace shaderjit {
namespace viewer {

namespace fs = std::filesystem;

ShaderCatalog::ShaderCatalog(const std::string &Folder) {
  std::error_code EC;
  if (!Folder.empty())
    Root = fs::canonical(Folder, EC);
  if (EC)
    Root.clear();
}

json ShaderCatalog::list() const {
  json Out = json::array();
  for (const std::string &N : Shader::shippedNames())
    Out.push_back({{"id", "shipped:" + N}, {"label", N + " (shipped)"}});
  std::vector<std::string> Files;
  std::error_code EC;
  if (!Root.empty())
    for (fs::directory_iterator It(Root, EC), End; !EC && It != End;
         It.increment(EC)) {
      std::string Name = It->path().filename().string();
      if (checkName(Name).empty() && !resolve(Name).empty())
        Files.push_back(Name);
      if (Files.size() >= 1000)
        break;
    }
  std::sort(Files.begin(), Files.end());
  for (const std::string &N : Files)
    Out.push_back({{"id", "file:" + N}, {"label", N}});
  return Out;
}

Result<std::shared_ptr<const Shader>>
ShaderCatalog::load(const std::string &Id, std::string &Label) const {
  if (Id.rfind("shipped:", 0) == 0) {
    std::string Name = Id.substr(8);
    auto Src = Shader::shippedSource(Name);
    if (!Src)
      raise(404, "no shipped shader named " + quote(Name));
    Label = Name + " (shipped)";
    return Shader::compileSource(*Src, Name + ".c");
  }
  if (Id.rfind("file:", 0) != 0)
    raise(400, "a shader id is \"shipped:NAME\" or \"file:NAME.c\", not " +
                   quote(Id));
  std::string Name = Id.substr(5);
  std::string Why = checkName(Name);
  if (!Why.empty())
    raise(400, "shader " + quote(Name) + ": " + Why);
  if (Root.empty())
    raise(404, "no shader folder: the scene is the built-in one; start "
               "`shaderjit serve` with --shaders DIR to open files");
  fs::path P = resolve(Name);
  if (P.empty()) {
    std::error_code EC;
    if (fs::exists(fs::symlink_status(Root / Name, EC)))
      raise(403, "shader " + quote(Name) +
                     " is not a regular file inside the shader folder");
    raise(404, "no shader " + quote(Name) + " in the shader folder");
  }
  std::error_code EC;
  if (fs::file_size(P, EC) > MaxShaderSourceBytes)
    raise(413, "shader " + quote(Name) + " is larger than 1 MiB");
  auto Text = readInputFile(P.string(), "shader file", MaxShaderSourceBytes);
  if (!Text)
    raise(500, "cannot read shader " + quote(Name));
  Label = Name;
  return Shader::compileSource(*Text, Name);
}

std::string ShaderCatalog::checkName(const std::string &Name) {
  if (Name.empty() || Name.size() > 255)
    return "a file name has 1 to 255 characters";
  if (Name[0] == '/')
    return "absolute paths are not allowed";
  if (Name.find("..") != std::string::npos)
    return "'..' is not allowed";
  for (char C : Name)
    if (!(std::isalnum((unsigned char)C) || C == '_' || C == '-' || C == '.' ||
          C == '+'))
      return C == '/' || C == '\\'
                 ? "only files directly in the shader folder can be opened"
                 : "a file name may hold letters, digits and _ - . + only";
  if (Name[0] == '.')
    return "hidden files are not shaders";
  if (Name.size() < 3 || Name.compare(Name.size() - 2, 2, ".c") != 0)
    return "a shader file name ends in .c";
  return "";
}

fs::path ShaderCatalog::resolve(const std::string &Name) const {
  std::error_code EC;
  fs::path P = fs::canonical(Root / Name, EC);
  if (EC || P.parent_path() != Root || !fs::is_regular_file(P, EC) || EC)
    return {};
  return P;
}

} // namespace viewer
} // namespace shaderjit
