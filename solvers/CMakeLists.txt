# The solver interface, the registry, the optimisation backends and one file per method. Every .cpp
# in this folder is compiled, so adding a method is adding its file (docs/adding-a-method.md).
file(GLOB RRB_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rrb_solvers ${RRB_SOLVER_SOURCES})
target_link_libraries(rrb_solvers PUBLIC rrb_problems PRIVATE rrb_warnings)
# Backends: one adapter each (ipopt_adapter.cpp, nlopt_adapter.cpp); their headers stay private.
target_link_libraries(rrb_solvers PRIVATE PkgConfig::IPOPT NLopt::nlopt)
