if(HION_WITH_CERES)
  add_executable(hion-plan plan.cpp)
  target_link_libraries(hion-plan PRIVATE hion::trainer hion::cli)
  hion_record_locations(hion-plan)  # its default weights: weights/ of the source tree
endif()
