# hion::model — the host-side model layer, without Ceres: the problem and file specs
# (spec.h), the systems registry (systems.h), a T-mano model built from a spec (setup.h), the
# strict JSON reader of every format (json_reader.h), strict JSON text and its deterministic
# layout (json_text.h), file helpers (files.h), where tools find what Hion ships (shipped_files.h), resource limits checked before work
# (resources.h), the config and weights formats (formats.h) and
# the seeded random stream (random.h). Everything that reads or writes a Hion file links this, and only
# this (codegen, the trainer, the baselines, the experiments).
find_package(nlohmann_json 3.11 REQUIRED)
add_library(hion_model STATIC src/formats.cpp src/files.cpp src/json_reader.cpp src/json_text.cpp
                              src/resources.cpp src/shipped_files.cpp)
add_library(hion::model ALIAS hion_model)
target_include_directories(hion_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_model PUBLIC hion::runtime nlohmann_json::nlohmann_json)
target_compile_options(hion_model PRIVATE -Wall -Wextra)
