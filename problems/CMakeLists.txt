# Robot models (model/), paths (path/), reading problem files and the catalogue (io/), load measures.
find_package(OpenSSL REQUIRED)
find_package(urdfdom REQUIRED)  # URDF reading for the spatial model (problems/model/urdf.cpp)
file(GLOB RRB_PROBLEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/path/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(rrb_problems ${RRB_PROBLEM_SOURCES})
target_include_directories(rrb_problems PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/rrbench>)
target_link_libraries(rrb_problems PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE OpenSSL::Crypto urdfdom::urdfdom_model rrb_warnings)
# The catalogue: the source tree's, or the installed copy when the source tree is gone.
target_compile_definitions(rrb_problems PRIVATE
  RRB_DEFAULT_CATALOGUE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/catalogue"
  RRB_INSTALLED_CATALOGUE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/rrbench/catalogue")
