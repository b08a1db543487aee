# A project that uses an installed fls3d: configure with
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix>
# (the prefix of `cmake --install <fls3d build> --prefix <prefix>`).
cmake_minimum_required(VERSION 3.16)
project(fls3d_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(fls3d 0.1 REQUIRED COMPONENTS solver io)

add_executable(solve_sample solve_sample.cc)
target_link_libraries(solve_sample PRIVATE fls3d::io fls3d::solver)
