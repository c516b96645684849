# The solver interface, the registry, and one file per method.
add_library(rrb_solvers status.cpp options.cpp stage.cpp registry.cpp linalg.cpp
            hs_pinv.cpp)
target_link_libraries(rrb_solvers PUBLIC rrb_problems PRIVATE rrb_warnings)
