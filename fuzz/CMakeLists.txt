# libFuzzer harnesses for every parser of user input (issue 21). A project of
# its own, configured with clang by `scripts/fls3d.sh fuzz`:
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
# It compiles only the parsers and what they call (not the solver), once,
# with coverage for libFuzzer and ASan + UBSan, so that the whole fuzz step
# stays within a few minutes on two cores.
cmake_minimum_required(VERSION 3.18)
project(fls3d_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzzers need clang (-fsanitize=fuzzer)")
endif()
get_filename_component(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(PNG REQUIRED)
find_package(glog REQUIRED)

set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
# The code under test, with the coverage libFuzzer steers by.
add_library(fuzz_parsers STATIC
  ${ROOT}/aris/aris_file.cc
  ${ROOT}/io/atomic_file.cc
  ${ROOT}/io/csv_table.cc
  ${ROOT}/io/frames_csv.cc
  ${ROOT}/label/label_manifest.cc
  ${ROOT}/label/label_outputs.cc
  ${ROOT}/io/npy_file.cc
  ${ROOT}/io/png_encoder.cc
  ${ROOT}/io/png_image.cc
  ${ROOT}/io/json_int.cc
  ${ROOT}/io/sonar_json.cc
  ${ROOT}/io/triplets_csv.cc
  ${ROOT}/aris/tum_poses.cc
  ${ROOT}/solver/rigid_motion.cc
  ${ROOT}/solver/sonar_model.cc
  ${ROOT}/datasets/recipe.cc
  ${ROOT}/datasets/albedo.cc
  ${ROOT}/datasets/motion_sampler.cc
  ${ROOT}/datasets/mount.cc
  ${ROOT}/datasets/noise.cc
  ${ROOT}/datasets/random.cc
  ${ROOT}/datasets/sensor_noise.cc
  ${ROOT}/datasets/sonar_renderer.cc
  ${ROOT}/datasets/scene.cc
  ${ROOT}/datasets/terrain.cc
  ${ROOT}/util/thread_pool.cc
)
target_include_directories(fuzz_parsers PUBLIC ${ROOT})
target_include_directories(fuzz_parsers SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_options(fuzz_parsers PUBLIC -O1 -g ${SANITIZE}
  -ffunction-sections -fdata-sections PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(fuzz_parsers PUBLIC Eigen3::Eigen
  nlohmann_json::nlohmann_json ${OpenCV_LIBS} PNG::PNG glog::glog)

set(FUZZERS aris frames_csv label_record npy png recipe sonar_json
    triplets_csv tum_poses)
foreach(name ${FUZZERS})
  add_executable(${name}_fuzzer ${name}_fuzzer.cc)
  target_compile_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer ${SANITIZE}
    -Wl,--gc-sections)
  target_link_libraries(${name}_fuzzer PRIVATE fuzz_parsers)
endforeach()
