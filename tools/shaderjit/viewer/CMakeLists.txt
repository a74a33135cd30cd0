# The viewer component of `shaderjit serve` (docs/viewer.md): the shader
# catalog, sessions, frame encoding and HTTP handlers, and the page (../web),
# embedded at build time. Its headers are its own: the tool and the viewer's
# tests include them from here.
find_package(PkgConfig REQUIRED)
# cpp-httplib (Debian builds it as a library; pkg-config gives the flags it
# was built with) and TurboJPEG for the drag previews.
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)

set(VIEWER_WEB_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../web)
set(VIEWER_WEB_FILES
  ${VIEWER_WEB_DIR}/index.html ${VIEWER_WEB_DIR}/app.js
  ${VIEWER_WEB_DIR}/frame.mjs ${VIEWER_WEB_DIR}/style.css)
list(JOIN VIEWER_WEB_FILES "|" VIEWER_WEB_ARG)
set(VIEWER_WEB_INC ${CMAKE_CURRENT_BINARY_DIR}/ViewerWeb.inc)
add_custom_command(OUTPUT ${VIEWER_WEB_INC}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${VIEWER_WEB_INC} -DROOT=${VIEWER_WEB_DIR}
          "-DFILES=${VIEWER_WEB_ARG}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedWeb.cmake
  DEPENDS ${VIEWER_WEB_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedWeb.cmake
  COMMENT "Embedding the viewer's web files"
  VERBATIM)

add_library(shaderjitViewer STATIC
  Catalog.cpp Frames.cpp Http.cpp Viewer.cpp ${VIEWER_WEB_INC})
target_include_directories(shaderjitViewer
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(shaderjitViewer
  PUBLIC shaderjit::shaderjit nlohmann_json::nlohmann_json PkgConfig::CPPHTTPLIB
  PRIVATE PkgConfig::TURBOJPEG TBB::tbb)
