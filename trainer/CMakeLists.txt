# hion::trainer — offline training on Ceres Solver (host only).
add_library(hion_trainer INTERFACE)
add_library(hion::trainer ALIAS hion_trainer)
target_include_directories(hion_trainer INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_trainer INTERFACE hion::runtime Ceres::ceres)
