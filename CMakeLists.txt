cmake_minimum_required(VERSION 3.16)
project(fls3d VERSION 0.1.0 LANGUAGES CXX)

# fls3d: elevation recovery for 2D forward-looking sonar (see README.md).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_TESTING "Build the unit and end-to-end tests" ON)
option(BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(FLS3D_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLS3D_WITH_TORCH "Build the optional LibTorch network" OFF)
option(FLS3D_WITH_PYTHON "Build the Python module fls3d (pybind11)" ON)
option(FLS3D_INSTALL "Generate the install rules (cmake --install)" ON)
option(FLS3D_WITH_JEMALLOC
  "Link the fls3d program and the benchmarks with jemalloc (docs/speed.md)" ON)

add_compile_options(-Wall -Wextra)
if(FLS3D_WITH_PYTHON)
  # The static libraries also link into the Python module, a shared object.
  # Without semantic interposition GCC optimizes PIC code as it does the
  # executables' default PIE code (calls within a library may be inlined).
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()
if(FLS3D_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops assuming glibc's malloc is 16-byte aligned under ASan and
  # frees with its own aligned allocator; objects that Debian's (unsanitized)
  # libceres allocates and our code frees (GradientChecker's results) would
  # then be freed the wrong way. Keep Eigen's ABI equal to libceres's.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

# Ceres before glog: Ceres exports its own glog target (COLMAP's lesson).
find_package(Ceres 2.1 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(gflags REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(Threads REQUIRED)
# Header-only k-d tree for the evaluation's nearest neighbours (eval/).
find_package(nanoflann REQUIRED)
# The program's allocator (apps/jemalloc_config.cc says why). Not under the
# sanitizers, which bring their own; without the package fls3d still builds,
# with glibc's malloc and slower solves.
# FLS3D_LINK_JEMALLOC says whether it is linked: JEMALLOC_FOUND alone stays
# cached when a build folder is configured again with the option off.
set(FLS3D_LINK_JEMALLOC OFF)
if(FLS3D_WITH_JEMALLOC AND NOT FLS3D_SANITIZE)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(JEMALLOC IMPORTED_TARGET jemalloc)
  endif()
  if(JEMALLOC_FOUND)
    set(FLS3D_LINK_JEMALLOC ON)
  else()
    message(WARNING "jemalloc not found (Debian: libjemalloc-dev): fls3d "
                    "uses glibc's malloc (docs/speed.md)")
  endif()
endif()

include(cmake/Fls3dHelpers.cmake)
if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# The repository's own test data (the real ARIS recording and beam tables,
# testdata/README.md), so that the tests need nothing beside the clone.
set(FLS3D_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/testdata")

add_subdirectory(util)
add_subdirectory(solver)
add_subdirectory(eval)
add_subdirectory(io)
add_subdirectory(aris)
add_subdirectory(writers)
add_subdirectory(datasets)
add_subdirectory(label)
if(FLS3D_WITH_TORCH)
  # Debian's libtorch-dev (LibTorch 1.13, CPU). Only distill/ and the two
  # commands built on it (distill, infer) link it; the default build never
  # looks for it.
  find_package(Torch REQUIRED)
  if(FLS3D_SANITIZE)
    message(FATAL_ERROR "FLS3D_WITH_TORCH and FLS3D_SANITIZE: Debian's "
                        "libtorch is not built for AddressSanitizer")
  endif()
endif()
# Always: distill/'s training state builds (and is tested) without LibTorch.
add_subdirectory(distill)
add_subdirectory(apps)
if(FLS3D_WITH_PYTHON)
  add_subdirectory(python)
endif()
# Targets fls3d::*, install rules and fls3dConfig.cmake (docs/library.md).
include(cmake/Fls3dInstall.cmake)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
