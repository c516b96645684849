# Runner, results and the rrbench executable.
add_library(rrb_bench rollout.cpp results.cpp runner.cpp paper_note.cpp start_optimiser.cpp cli.cpp
            suite.cpp suite_run.cpp report.cpp gnuplot.cpp)
add_dependencies(rrb_bench rrb_git_version)
target_include_directories(rrb_bench PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rrb_bench PUBLIC rrb_solvers PRIVATE rrb_warnings CLI11::CLI11)
target_compile_definitions(rrb_bench PRIVATE
  RRB_VERSION="${PROJECT_VERSION}"
  RRB_COMPILER="${RRB_COMPILER}"
  RRB_CXX_FLAGS="${RRB_CXX_FLAGS}"
  RRB_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  RRB_IPOPT_VERSION="${IPOPT_VERSION}"
  RRB_NLOPT_VERSION="${NLopt_VERSION}"
  RRB_DEFAULT_SUITE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/suites"
  RRB_INSTALLED_SUITE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/rrbench/suites")

add_executable(rrbench main.cpp)
target_link_libraries(rrbench PRIVATE rrb_bench rrb_warnings)
add_subdirectory(micro)
