if(HION_WITH_CERES)
  add_executable(hion-plan plan.cpp)
  target_link_libraries(hion-plan PRIVATE hion::trainer hion::cli)
endif()
