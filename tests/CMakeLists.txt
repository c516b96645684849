# One test executable per file: rrb_add_test(NAME SOURCE [extra libraries...]).
include(GoogleTest)
function(rrb_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rrb_bench GTest::gtest_main rrb_warnings)
  target_compile_definitions(${name} PRIVATE RRB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             RRB_RRBENCH="$<TARGET_FILE:rrbench>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

find_package(mujoco REQUIRED)

rrb_add_test(test_model test_model.cpp)
rrb_add_test(test_mujoco test_mujoco.cpp)
target_link_libraries(test_mujoco PRIVATE mujoco::mujoco)
rrb_add_test(test_paths test_paths.cpp)
rrb_add_test(test_problem test_problem.cpp)
rrb_add_test(test_options test_options.cpp)
rrb_add_test(test_rollout test_rollout.cpp)
rrb_add_test(test_cli test_cli.cpp)
rrb_add_test(test_hs_methods test_hs_methods.cpp)
rrb_add_test(test_methods test_methods.cpp)
rrb_add_test(test_tma test_tma.cpp)
rrb_add_test(test_bad_input test_bad_input.cpp)
rrb_add_test(test_nk_inv_inertia test_nk_inv_inertia.cpp)
rrb_add_test(test_inf_local test_inf_local.cpp)
rrb_add_test(test_lp_inf_local test_lp_inf_local.cpp)
rrb_add_test(test_inf_global test_inf_global.cpp)
rrb_add_test(test_damping test_damping.cpp)
# The installed tree and an out-of-tree method (examples/custom-method).
add_test(NAME install.out_of_tree_method
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.out_of_tree_method PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
rrb_add_test(test_start test_start.cpp)
rrb_add_test(test_generate test_generate.cpp)
rrb_add_test(test_allocations test_allocations.cpp)
rrb_add_test(test_suite test_suite.cpp)
rrb_add_test(test_record test_record.cpp)
rrb_add_test(test_report test_report.cpp)
find_package(PNG REQUIRED)  # the report test decodes the PNGs it checks
target_link_libraries(test_report PRIVATE PNG::PNG)
# The spatial model (problems/model/): invariants, two independent engines, the bad-URDF corpus.
rrb_add_test(test_spatial_model test_spatial_model.cpp)
rrb_add_test(test_spatial_mujoco test_spatial_mujoco.cpp)
target_link_libraries(test_spatial_mujoco PRIVATE mujoco::mujoco)
find_package(orocos_kdl REQUIRED)  # KDL: the second independent engine of the spatial-model tests
find_package(urdfdom REQUIRED)
rrb_add_test(test_spatial_kdl test_spatial_kdl.cpp)
target_link_libraries(test_spatial_kdl PRIVATE ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
target_include_directories(test_spatial_kdl PRIVATE ${orocos_kdl_INCLUDE_DIRS})
rrb_add_test(test_bad_urdf test_bad_urdf.cpp)
rrb_add_test(test_spatial_allocations test_spatial_allocations.cpp)
# The methods on tasks of m rows and on the arms (the catalogue's spatial problems).
rrb_add_test(test_spatial_methods test_spatial_methods.cpp)
