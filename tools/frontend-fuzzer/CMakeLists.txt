# libFuzzer needs clang: configure with CMAKE_CXX_COMPILER=clang++-19.
add_executable(shaderjit-frontend-fuzzer FrontendFuzzer.cpp)
target_compile_options(shaderjit-frontend-fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(shaderjit-frontend-fuzzer PRIVATE -fsanitize=fuzzer)
target_link_libraries(shaderjit-frontend-fuzzer PRIVATE shaderjitFrontend)
