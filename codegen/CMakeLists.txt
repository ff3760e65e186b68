# hion-codegen — weights JSON -> one self-contained C++17 controller header (docs/codegen.md).
#
# Needs the model layer only (the weights reader, the systems registry): no Ceres.
# The helper code the generator copies into headers lives in templates/ as C++ text; at build
# time cmake/embed_templates.cmake turns it into string constants (templates.cpp in the build
# folder), so editing a template rebuilds the tool and the tool needs no source tree to run.
set(_codegen_templates
  exp_of_negative_double.h exp_of_negative_float_cortex_m.h exp_of_negative_float_host.h
  exp_of_negative_generic.h sigmoid_pair.h mlp_rows.h cortex_m_layers.h host_layers.h
  series/neg.h series/add.h series/sub.h series/add_constant.h series/constant_minus.h
  series/scale.h series/divide_by_constant.h series/mul.h series/div.h series/constant_divide.h
  series/exp.h series/log.h series/sigmoid.h series/tanh.h series/sin_cos.h series/sin.h
  series/cos.h series/pow.h)
set(_codegen_template_files ${_codegen_templates})
list(TRANSFORM _codegen_template_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/templates/)
set(_codegen_templates_cpp ${CMAKE_CURRENT_BINARY_DIR}/templates.cpp)
add_custom_command(
  OUTPUT ${_codegen_templates_cpp}
  COMMAND ${CMAKE_COMMAND} -DTEMPLATE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/templates
          "-DTEMPLATES=${_codegen_templates}" -DOUT=${_codegen_templates_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_templates.cmake
  DEPENDS ${_codegen_template_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_templates.cmake
  COMMENT "hion-codegen: embedding codegen/templates"
  VERBATIM)

add_library(hion_codegen STATIC
  src/generator.cpp src/header_writer.cpp src/network_emitter.cpp src/system_emitter.cpp
  src/evaluate_emitter.cpp src/text.cpp src/sha256.cpp src/expression.cpp
  src/namespace_name.cpp src/global_names.cpp)
add_library(hion::codegen_library ALIAS hion_codegen)
target_include_directories(hion_codegen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The embedded templates are a library of their own: they do not depend on the systems, so the
# copies of the generator that hion_add_system() builds link them as they are.
add_library(hion_codegen_templates STATIC ${_codegen_templates_cpp})
target_include_directories(hion_codegen_templates PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hion_codegen PUBLIC hion::model PRIVATE hion_codegen_templates)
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
