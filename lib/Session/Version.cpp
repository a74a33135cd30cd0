//===- Version.cpp - The library's version --------------------------------===//

#include "shaderjit/Version.h"

namespace shaderjit {

const char *version() { return SHADERJIT_VERSION_STRING; }

} // namespace shaderjit
