# hion::trainer — offline training on Ceres Solver (host only): PMP residuals, collocation, the
# reverse pass, the schedule of solves, checkpoints, held-out evaluation; hion-train and
# hion-evaluate.
add_library(hion_trainer STATIC src/trainer.cpp src/schedule.cpp src/checkpoint.cpp
                              src/evaluation.cpp src/levenberg_marquardt.cpp src/dense_blas.cpp)
add_library(hion::trainer ALIAS hion_trainer)
target_include_directories(hion_trainer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OpenBLAS for the "lm_blas" solver's normal equations (dense_blas.h): it chooses this CPU's
# kernels at run time, and its thread count can be set (openblas_set_num_threads).
set(BLA_VENDOR OpenBLAS)
find_package(BLAS REQUIRED)
find_package(Threads REQUIRED)
target_link_libraries(hion_trainer PUBLIC hion::model hion::ocp Ceres::ceres
                      PRIVATE BLAS::BLAS Threads::Threads)
target_compile_options(hion_trainer PRIVATE -Wall -Wextra)

add_executable(hion-train tools/hion_train.cpp)
target_link_libraries(hion-train PRIVATE hion::trainer hion::cli)
target_compile_options(hion-train PRIVATE -Wall -Wextra)

add_executable(hion-evaluate tools/hion_evaluate.cpp)
target_link_libraries(hion-evaluate PRIVATE hion::trainer hion::cli)
target_compile_options(hion-evaluate PRIVATE -Wall -Wextra)

install(TARGETS hion-train hion-evaluate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
