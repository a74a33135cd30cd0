# Writes OUTPUT, a C++ fragment holding the dialect headers (HEADERS, a
# |-separated list; the first is the one every shader includes) and the
# shipped shaders (SHADERS, a |-separated list) as raw string literals.
# Run as: cmake -DOUTPUT=... -DHEADERS=... -DSHADERS=... -P EmbedSources.cmake
set(Body "struct EmbeddedFile { const char *Name; const char *Text; };\n")
string(APPEND Body "static const EmbeddedFile DialectHeaders[] = {\n")
string(REPLACE "|" ";" HEADERS "${HEADERS}")
foreach(Header ${HEADERS})
  get_filename_component(Name ${Header} NAME)
  file(READ ${Header} Text)
  string(APPEND Body "  {\"${Name}\", R\"sj_embed(${Text})sj_embed\"},\n")
endforeach()
string(APPEND Body "};\n")
string(APPEND Body "struct ShippedShader { const char *Name; const char *Source; };\n")
string(APPEND Body "static const ShippedShader ShippedShaders[] = {\n")
string(REPLACE "|" ";" SHADERS "${SHADERS}")
foreach(Shader ${SHADERS})
  get_filename_component(Name ${Shader} NAME_WE)
  file(READ ${Shader} Text)
  string(APPEND Body "  {\"${Name}\", R\"sj_embed(${Text})sj_embed\"},\n")
endforeach()
string(APPEND Body "};\n")
file(WRITE ${OUTPUT}.tmp "${Body}")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
