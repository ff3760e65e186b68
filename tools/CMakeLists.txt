# hion::cli — the command line every tool shares: flags declared once, strict parsing, --help and
# --version generated from the declarations, one error format (tools/include/hion/cli/cli.h).
# Pure C++17 standard library: no Ceres, no JSON library, no other Hion library.
add_library(hion_cli STATIC src/cli.cpp)
add_library(hion::cli ALIAS hion_cli)
target_include_directories(hion_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(hion_cli PRIVATE HION_PROJECT_VERSION="${PROJECT_VERSION}")
target_compile_options(hion_cli PRIVATE -Wall -Wextra)
