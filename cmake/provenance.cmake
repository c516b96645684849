# Build-time provenance for results files: git commit (refreshed on every build), compiler, flags.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _rrb_bt)
set(RRB_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
set(RRB_CXX_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_rrb_bt}}")
string(STRIP "${RRB_CXX_FLAGS}" RRB_CXX_FLAGS)
set(RRB_GIT_HEADER "${CMAKE_BINARY_DIR}/generated/rrb_git.hpp")
add_custom_target(rrb_git_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${RRB_GIT_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${RRB_GIT_HEADER}
  COMMENT "Reading the git commit")
