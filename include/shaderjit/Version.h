//===- shaderjit/Version.h - The library's version --------------*- C++ -*-===//
#ifndef SHADERJIT_VERSION_H
#define SHADERJIT_VERSION_H

#define SHADERJIT_VERSION_STRING "0.1.0"

namespace shaderjit {

/// The version of the library linked at run time.
const char *version();

} // namespace shaderjit

#endif
