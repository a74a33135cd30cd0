# The bottom of the stack: diagnostics, users' files, timing (public
# headers in include/shaderjit), and the header-only shade ABI and
# analysis-manager helper that every compiler component shares.
shaderjit_component(shaderjitSupport
  Diagnostic.cpp
  InputFile.cpp
  Plane.cpp)
