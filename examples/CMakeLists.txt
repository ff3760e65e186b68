add_subdirectory(plan)
add_subdirectory(firmware)  # hion-codegen makes its controller header (no Ceres needed)
