# fls3d_add_test(NAME <name> SOURCES <files...> LIBS <targets...>)
# Builds one GoogleTest binary and registers each of its tests with CTest.
function(fls3d_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${ARG_NAME} PRIVATE
    FLS3D_TEST_DATA_DIR="${FLS3D_TEST_DATA_DIR}"
    FLS3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FLS3D_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS unit)
endfunction()

# fls3d_add_benchmark(NAME <name> SOURCES <files...> LIBS <targets...>)
function(fls3d_add_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} benchmark::benchmark)
endfunction()
