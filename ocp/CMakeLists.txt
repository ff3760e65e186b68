# hion::ocp — optimal-control problems solved directly, on Ceres: the Hamiltonian and its
# gradients (by Jets), and the direct-transcription solver (the trainer's oracle, the ideal NMPC
# baseline, the open-loop optimum of hion-sim). Header-only.
add_library(hion_ocp INTERFACE)
add_library(hion::ocp ALIAS hion_ocp)
target_include_directories(hion_ocp INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hion_ocp INTERFACE hion::runtime Ceres::ceres)
