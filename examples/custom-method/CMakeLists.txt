# An out-of-tree project with a method of its own, run through the suite's command line.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where rrbench is installed> && cmake --build build
#   build/my-bench list            # the suite's methods and this one
#   build/my-bench run -m example-damped-pinv -m hs-pinv
cmake_minimum_required(VERSION 3.25)
project(custom_method LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(rrbench 0.1 REQUIRED)

add_executable(my-bench main.cpp damped_pinv.cpp)
target_link_libraries(my-bench PRIVATE rrbench::bench)
