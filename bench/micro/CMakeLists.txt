# Google Benchmark micro-benchmarks of the model's pieces and one step of every local method
# (`make bench-micro`).
find_package(benchmark REQUIRED)
add_executable(rrb_micro micro.cpp)
target_link_libraries(rrb_micro PRIVATE rrb_bench benchmark::benchmark rrb_warnings)
