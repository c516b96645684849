# The method interface at the top (method.hpp, options.hpp, stage.hpp, status.hpp, the registry),
# numerical kernels (kernels/), optimisation backends (backends/: the Ipopt and NLopt adapters, the
# dense simplex) and one file per method (methods/). Every .cpp in methods/ is a method: the folder
# is the list, and adding a method is adding its file there (docs/adding-a-method.md).
file(GLOB RRB_SOLVER_CORE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB RRB_SOLVER_KERNELS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kernels/*.cpp)
file(GLOB RRB_SOLVER_BACKENDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/backends/*.cpp)
file(GLOB RRB_METHODS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/methods/*.cpp)
add_library(rrb_solvers ${RRB_SOLVER_CORE} ${RRB_SOLVER_KERNELS} ${RRB_SOLVER_BACKENDS} ${RRB_METHODS})
target_link_libraries(rrb_solvers PUBLIC rrb_problems PRIVATE rrb_warnings)
# Backends: one adapter each (backends/ipopt_adapter.cpp, backends/nlopt_adapter.cpp); Ipopt's and
# NLopt's headers stay inside them.
target_link_libraries(rrb_solvers PRIVATE PkgConfig::IPOPT NLopt::nlopt)
