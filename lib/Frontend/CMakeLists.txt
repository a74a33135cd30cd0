file(GLOB SHIPPED_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.c)
set(DIALECT_HEADER ${PROJECT_SOURCE_DIR}/lib/Runtime/include/shaderjit.h)
set(EMBEDDED ${CMAKE_CURRENT_BINARY_DIR}/ShippedShaders.inc)
# A ;-list would split into several command arguments.
string(REPLACE ";" "|" SHIPPED_SHADERS_ARG "${SHIPPED_SHADERS}")
add_custom_command(OUTPUT ${EMBEDDED}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${EMBEDDED} -DHEADER=${DIALECT_HEADER}
          "-DSHADERS=${SHIPPED_SHADERS_ARG}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedSources.cmake
  DEPENDS ${DIALECT_HEADER} ${SHIPPED_SHADERS}
          ${PROJECT_SOURCE_DIR}/cmake/EmbedSources.cmake
  COMMENT "Embedding the dialect header and shipped shaders"
  VERBATIM)

shaderjit_component(shaderjitFrontend
  Frontend.cpp
  DialectChecker.cpp
  Canonicalize.cpp
  ${EMBEDDED})
target_include_directories(shaderjitFrontend PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(shaderjitFrontend PUBLIC shaderjitRender PRIVATE shaderjit_llvm)

# Coverage feedback for the libFuzzer target comes from the front end itself.
if(SHADERJIT_LIBFUZZER)
  target_compile_options(shaderjitFrontend PRIVATE -fsanitize=fuzzer-no-link)
endif()
