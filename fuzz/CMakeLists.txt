# libFuzzer targets (clang only): configure with -DRRB_FUZZ=ON and CXX=clang++ (make fuzz).
add_executable(fuzz_problem fuzz_problem.cpp)
target_link_libraries(fuzz_problem PRIVATE rrb_bench)
target_compile_options(fuzz_problem PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_problem PRIVATE -fsanitize=fuzzer)
