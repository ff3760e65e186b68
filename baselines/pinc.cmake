# PINC (Antonelo et al. 2024): the physics-informed prediction network, its trainer and its MPC.
# Included from baselines/CMakeLists.txt. Needs Ceres (the trainer library).
if(TARGET hion::trainer)
  add_library(hion_pinc STATIC ${CMAKE_CURRENT_LIST_DIR}/src/pinc_io.cpp
                               ${CMAKE_CURRENT_LIST_DIR}/src/pinc_training.cpp)
  add_library(hion::pinc ALIAS hion_pinc)
  # The trainer: PINC's network is trained with the same reverse pass and collocation sampling.
  target_link_libraries(hion_pinc PUBLIC hion::baselines hion::model hion::trainer)
  target_compile_options(hion_pinc PRIVATE -Wall -Wextra)

  add_executable(hion-train-pinc ${CMAKE_CURRENT_LIST_DIR}/tools/hion_train_pinc.cpp)
  target_link_libraries(hion-train-pinc PRIVATE hion::pinc hion::cli)
  target_compile_options(hion-train-pinc PRIVATE -Wall -Wextra)
  install(TARGETS hion-train-pinc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
