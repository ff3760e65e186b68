add_executable(hion-plan plan.cpp)
target_link_libraries(hion-plan PRIVATE hion::runtime)
