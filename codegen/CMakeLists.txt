# hion-codegen — weights JSON -> one self-contained C++17 controller header (docs/codegen.md).
#
# Needs the model layer only (the weights reader, the systems registry): no Ceres.
add_library(hion_codegen STATIC src/generator.cpp src/expression.cpp)
add_library(hion::codegen_library ALIAS hion_codegen)
target_include_directories(hion_codegen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_codegen PUBLIC hion::model)
target_compile_options(hion_codegen PRIVATE -Wall -Wextra)

add_executable(hion-codegen tools/hion_codegen.cpp)
target_link_libraries(hion-codegen PRIVATE hion_codegen hion::cli)
target_compile_options(hion-codegen PRIVATE -Wall -Wextra)
# The same name as the installed, imported executable, so hion_add_controller() reads alike in
# this tree, in a parent project (add_subdirectory) and after find_package(hion).
set_target_properties(hion-codegen PROPERTIES EXPORT_NAME codegen)
add_executable(hion::codegen ALIAS hion-codegen)

include(${CMAKE_CURRENT_SOURCE_DIR}/HionCodegen.cmake)

install(TARGETS hion-codegen EXPORT hionTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/HionCodegen.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hion)
