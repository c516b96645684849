# `cmake --install` puts the libraries, headers, the rrbench executable, the catalogue and a CMake
# package in place, so that an out-of-tree project can find_package(rrbench) and link
# rrbench::problems, rrbench::solvers and rrbench::bench (examples/custom-method).
include(CMakePackageConfigHelpers)

set_target_properties(rrb_problems PROPERTIES EXPORT_NAME problems)
set_target_properties(rrb_solvers PROPERTIES EXPORT_NAME solvers)
set_target_properties(rrb_bench PROPERTIES EXPORT_NAME bench)
add_library(rrbench::problems ALIAS rrb_problems)
add_library(rrbench::solvers ALIAS rrb_solvers)
add_library(rrbench::bench ALIAS rrb_bench)

install(TARGETS rrb_problems rrb_solvers rrb_bench rrbench EXPORT rrbenchTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir problems solvers bench)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rrbench/${dir}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "micro" EXCLUDE PATTERN "suites" EXCLUDE PATTERN "catalogue" EXCLUDE)
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/problems/catalogue/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rrbench/catalogue)
# The arms' URDF files, which catalogue problems name as ../robots/*.urdf.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/problems/robots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rrbench/robots)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/bench/suites/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rrbench/suites)

set(RRB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rrbench)
install(EXPORT rrbenchTargets NAMESPACE rrbench:: DESTINATION ${RRB_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rrbenchConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/rrbenchConfig.cmake INSTALL_DESTINATION ${RRB_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/rrbenchConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/rrbenchConfig.cmake ${CMAKE_BINARY_DIR}/rrbenchConfigVersion.cmake
        DESTINATION ${RRB_CMAKE_DIR})
