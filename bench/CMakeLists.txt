# Benchmarks (Google Benchmark). Not part of the test suite: timings are reported, never asserted.
find_package(benchmark REQUIRED)
add_executable(jacobian_bench jacobian_bench.cpp)
target_link_libraries(jacobian_bench PRIVATE hion::trainer benchmark::benchmark)
