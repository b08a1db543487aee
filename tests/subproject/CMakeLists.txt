# A parent project that adds fls3d with add_subdirectory (as FetchContent
# does) and links the build tree's ALIAS targets: the build must not assume
# fls3d is the top-level project (tests/subproject_test.sh).
cmake_minimum_required(VERSION 3.16)
project(fls3d_parent LANGUAGES CXX)
set(BUILD_TESTING OFF CACHE BOOL "" FORCE)
set(FLS3D_WITH_PYTHON OFF CACHE BOOL "" FORCE)
add_subdirectory(${FLS3D_SOURCE} fls3d)
add_executable(solve_sample ${FLS3D_SOURCE}/examples/consumer/solve_sample.cc)
target_link_libraries(solve_sample PRIVATE fls3d::io fls3d::solver)
