# Writes OUTPUT, a C++ fragment holding the dialect header (HEADER) and the
# shipped shaders (SHADERS, a |-separated list) as raw string literals.
# Run as: cmake -DOUTPUT=... -DHEADER=... -DSHADERS=... -P EmbedSources.cmake
file(READ ${HEADER} HeaderText)
set(Body "static const char DialectHeader[] = R\"sj_embed(${HeaderText})sj_embed\";\n")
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
