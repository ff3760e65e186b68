# hion::sim (sim/): closed loops of the runtime's controller and a generated header.
set_property(DIRECTORY PROPERTY LABELS sim)  # ctest -L sim (tests/README.md)
hion_add_test(hil_test hion::model)
target_link_libraries(hil_test PRIVATE hion::sim)
hion_add_controller(hil_vdp_compare_controller WEIGHTS ${PROJECT_SOURCE_DIR}/weights/vdp-compare.json
                    SCALAR float NAMESPACE vdp_compare HEADER vdp_compare_controller.hpp)
hion_add_controller(hil_vdp_compare_u20_controller WEIGHTS ${PROJECT_SOURCE_DIR}/weights/vdp-compare-u20.json
                    SCALAR float NAMESPACE vdp_compare_u20 HEADER vdp_compare_u20_controller.hpp)
target_link_libraries(hil_test PRIVATE hil_vdp_compare_controller hil_vdp_compare_u20_controller)
target_compile_definitions(hil_test PRIVATE HION_WEIGHTS_DIR="${PROJECT_SOURCE_DIR}/weights")
