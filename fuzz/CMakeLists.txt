# libFuzzer targets (clang only): configure with -DRRB_FUZZ=ON and CXX=clang++ (make fuzz).
#   fuzz_problem: the problem and suite loaders and the method-spec parser
#   fuzz_gnuplot: the strings that reach gnuplot scripts (quote, safe_name)
#   fuzz_urdf:    the URDF reader (urdfdom, then the chain's checks)
foreach(target fuzz_problem fuzz_gnuplot fuzz_urdf)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE rrb_bench)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
