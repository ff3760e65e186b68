# hion::trainer — offline training on Ceres Solver (host only).
find_package(nlohmann_json 3.11 REQUIRED)
add_library(hion_trainer STATIC src/trainer.cpp src/json_io.cpp src/checkpoint.cpp src/evaluation.cpp)
add_library(hion::trainer ALIAS hion_trainer)
target_include_directories(hion_trainer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_trainer PUBLIC hion::runtime Ceres::ceres nlohmann_json::nlohmann_json)
target_compile_options(hion_trainer PRIVATE -Wall -Wextra)

add_executable(hion-train tools/hion_train.cpp)
target_link_libraries(hion-train PRIVATE hion::trainer hion::cli)
target_compile_options(hion-train PRIVATE -Wall -Wextra)

add_executable(hion-evaluate tools/hion_evaluate.cpp)
target_link_libraries(hion-evaluate PRIVATE hion::trainer hion::cli)
target_compile_options(hion-evaluate PRIVATE -Wall -Wextra)
