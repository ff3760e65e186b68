add_subdirectory(plan)
if(HION_WITH_CERES)
  add_subdirectory(firmware)  # needs hion-codegen for its controller header
endif()
