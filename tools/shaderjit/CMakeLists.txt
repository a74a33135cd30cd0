add_executable(shaderjit-tool
  main.cpp
  Common.cpp
  InfoCheck.cpp
  Render.cpp
  Specialize.cpp
  Demo.cpp
  Verify.cpp
  Bench.cpp)
set_target_properties(shaderjit-tool PROPERTIES OUTPUT_NAME shaderjit)
target_link_libraries(shaderjit-tool PRIVATE shaderjit::shaderjit CLI11::CLI11)
# shaderjit bench: JSON output, and where bench/plot.py lives.
target_link_libraries(shaderjit-tool PRIVATE nlohmann_json::nlohmann_json)
set_source_files_properties(Bench.cpp PROPERTIES COMPILE_DEFINITIONS
  SHADERJIT_BENCH_DIR="${PROJECT_SOURCE_DIR}/bench")
# shaderjit serve: cpp-httplib (Debian builds it as a library; pkg-config
# gives the flags it was built with) and the page, embedded at build time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPPHTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
set(VIEWER_WEB_DIR ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(VIEWER_WEB_FILES
  ${VIEWER_WEB_DIR}/index.html ${VIEWER_WEB_DIR}/app.js ${VIEWER_WEB_DIR}/style.css)
list(JOIN VIEWER_WEB_FILES "|" VIEWER_WEB_ARG)
set(VIEWER_WEB_INC ${CMAKE_CURRENT_BINARY_DIR}/ViewerWeb.inc)
add_custom_command(OUTPUT ${VIEWER_WEB_INC}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${VIEWER_WEB_INC} -DROOT=${VIEWER_WEB_DIR}
          "-DFILES=${VIEWER_WEB_ARG}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedWeb.cmake
  DEPENDS ${VIEWER_WEB_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedWeb.cmake
  COMMENT "Embedding the viewer's web files"
  VERBATIM)
target_sources(shaderjit-tool PRIVATE Serve.cpp ${VIEWER_WEB_INC})
target_include_directories(shaderjit-tool PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(shaderjit-tool PRIVATE PkgConfig::CPPHTTPLIB
  nlohmann_json::nlohmann_json TBB::tbb)
set_target_properties(shaderjit-tool PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS shaderjit-tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
