# hion::trainer — offline training on Ceres Solver (host only).
add_library(hion_trainer STATIC src/trainer.cpp)
add_library(hion::trainer ALIAS hion_trainer)
target_include_directories(hion_trainer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_trainer PUBLIC hion::runtime Ceres::ceres)
target_compile_options(hion_trainer PRIVATE -Wall -Wextra)
