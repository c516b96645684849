cmake_minimum_required(VERSION 3.25)
project(rrbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Shared libraries: methods register themselves from static initialisers, which a static archive
# would let the linker drop; a shared library keeps every registration without link tricks.
set(BUILD_SHARED_LIBS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(RRB_WERROR "Treat warnings as errors (CI sets this)" OFF)
option(RRB_BUILD_TESTS "Build the unit tests" ON)
option(RRB_BUILD_BENCHMARKS "Build the micro-benchmarks, rrb_micro (Google Benchmark, GLPK, CLP)" ON)
option(RRB_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RRB_FUZZ "Build the libFuzzer targets (clang)" OFF)

if(RRB_SANITIZE OR RRB_FUZZ)
  # Every target, so the libraries are instrumented too; UB is fatal, not just reported.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RRB_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_library(rrb_warnings INTERFACE)
target_compile_options(rrb_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${RRB_WERROR}>:-Werror>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

include(GNUInstallDirs)
include(cmake/provenance.cmake)
# Installed binaries find the installed libraries.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

add_subdirectory(problems)
add_subdirectory(solvers)
add_subdirectory(bench)

if(RRB_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/install.cmake)

if(RRB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
