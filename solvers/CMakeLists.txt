# The solver interface, the registry, and one file per method.
add_library(rrb_solvers status.cpp options.cpp stage.cpp registry.cpp linalg.cpp)
target_link_libraries(rrb_solvers PUBLIC rrb_problems PRIVATE rrb_warnings)

# Optimisation backends: one adapter each; their headers stay private to this library.
target_sources(rrb_solvers PRIVATE ipopt_adapter.cpp)

# Infinity-norm baselines.
target_sources(rrb_solvers PRIVATE inf_local.cpp ipopt_inf_local.cpp)
target_link_libraries(rrb_solvers PRIVATE PkgConfig::IPOPT)

# Hollerbach-Suh local torque optimisation family.
target_sources(rrb_solvers PRIVATE hs_pinv.cpp hs_inertia_pinv.cpp hs_min_torque.cpp hs_min_torque_range.cpp
               weighted_torque.cpp)
# The paper's two algorithms (Sadigh and Tahmasian).
target_sources(rrb_solvers PRIVATE weighted_pinv.cpp tma.cpp)
