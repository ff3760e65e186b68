if(HION_WITH_CERES)
  add_executable(hion-plan plan.cpp)
  target_link_libraries(hion-plan PRIVATE hion::trainer hion::cli)
  target_compile_definitions(hion-plan PRIVATE
    HION_DEFAULT_WEIGHTS="${PROJECT_SOURCE_DIR}/weights/double-integrator.json")
endif()
