# fls3d_add_test(NAME <name> SOURCES <files...> LIBS <targets...>
#                [LABEL <label>])
# Builds one GoogleTest binary and registers each of its tests with CTest,
# labelled LABEL: "unit" unless given (the LibTorch tests are "torch", which
# `fls3d.sh torch-test` runs; the sanitizer build has no Torch). One label:
# gtest_discover_tests flattens a list of labels into separate properties.
function(fls3d_add_test)
  cmake_parse_arguments(ARG "" "NAME;LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${ARG_NAME} PRIVATE
    FLS3D_TEST_DATA_DIR="${FLS3D_TEST_DATA_DIR}"
    FLS3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FLS3D_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${ARG_LABEL})
endfunction()

# fls3d_add_benchmark(NAME <name> SOURCES <files...> LIBS <targets...>)
function(fls3d_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  # The program's allocator, so that a benchmark measures what fls3d runs.
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} benchmark::benchmark
    fls3d_allocator)
endfunction()
