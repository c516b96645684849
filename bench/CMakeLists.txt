# The benchmark layer: running methods (run/), the results format (record/), suites (suite/), reports
# (report/), the paper note (paper/), and the rrbench command line (cli.cpp, main.cpp).
file(GLOB RRB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli.cpp ${CMAKE_CURRENT_SOURCE_DIR}/run/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/record/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/suite/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/paper/*.cpp)
add_library(rrb_bench ${RRB_BENCH_SOURCES})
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
# The micro-benchmarks: left out of the sanitized build (make sanitize), which times nothing.
if(RRB_BUILD_BENCHMARKS)
  add_subdirectory(micro)
endif()
