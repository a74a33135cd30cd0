# Writes OUTPUT, a C++ fragment holding the dialect headers (HEADERS, a
# |-separated list; the first is the one every shader includes) and the
# shipped shaders (SHADERS, a |-separated list) as raw string literals.
# Run as: cmake -DOUTPUT=... -DHEADERS=... -DSHADERS=... -P EmbedSources.cmake

# Appends `static const TYPE ARRAY[] = {{"name", R"(text)"}, ...};` to Body,
# naming each file of the |-separated FILES by NAME_PART (NAME or NAME_WE).
function(embed_files TYPE ARRAY FILES NAME_PART)
  set(Text "static const ${TYPE} ${ARRAY}[] = {\n")
  string(REPLACE "|" ";" FILES "${FILES}")
  foreach(File ${FILES})
    get_filename_component(Name ${File} ${NAME_PART})
    file(READ ${File} Content)
    string(APPEND Text "  {\"${Name}\", R\"sj_embed(${Content})sj_embed\"},\n")
  endforeach()
  string(APPEND Text "};\n")
  set(Body "${Body}${Text}" PARENT_SCOPE)
endfunction()

set(Body "struct EmbeddedFile { const char *Name; const char *Text; };\n")
embed_files(EmbeddedFile DialectHeaders "${HEADERS}" NAME)
string(APPEND Body "struct ShippedShader { const char *Name; const char *Source; };\n")
embed_files(ShippedShader ShippedShaders "${SHADERS}" NAME_WE)
file(WRITE ${OUTPUT}.tmp "${Body}")
file(COPY_FILE ${OUTPUT}.tmp ${OUTPUT} ONLY_IF_DIFFERENT)
