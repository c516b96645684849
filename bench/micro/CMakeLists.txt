# Google Benchmark micro-benchmarks of the model's pieces and one step of every local method
# (`make bench-micro`).
find_package(benchmark REQUIRED)
add_executable(rrb_micro micro.cpp spatial.cpp)
target_link_libraries(rrb_micro PRIVATE rrb_bench benchmark::benchmark rrb_warnings)
# The spatial model against KDL and MuJoCo (spatial.cpp), on the URDF files of problems/robots/.
find_package(mujoco REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
target_link_libraries(rrb_micro PRIVATE mujoco::mujoco ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
target_include_directories(rrb_micro PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_compile_definitions(rrb_micro PRIVATE RRB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
