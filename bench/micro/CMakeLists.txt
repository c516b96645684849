# Google Benchmark micro-benchmarks of the model's pieces and one step of every local method
# (`make bench-micro`), and lp-inf-local against GLPK and CLP (lp_peers.cpp).
find_package(benchmark REQUIRED)
# GLPK and CLP are benchmark-only comparators: linked to rrb_micro alone, never to the library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)
add_executable(rrb_micro micro.cpp spatial.cpp lp_peers.cpp lp_peer_solvers.cpp)
target_include_directories(rrb_micro PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(rrb_micro PRIVATE rrb_bench benchmark::benchmark rrb_warnings PkgConfig::CLP ${GLPK_LIBRARY})
# The spatial model against KDL and MuJoCo (spatial.cpp), on the URDF files of problems/robots/.
find_package(mujoco REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
target_link_libraries(rrb_micro PRIVATE mujoco::mujoco ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
target_include_directories(rrb_micro PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(rrb_micro PRIVATE RRB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
