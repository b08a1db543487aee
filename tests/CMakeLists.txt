# End-to-end tests: they run the fls3d binary as a user would.
fls3d_add_test(NAME cli_test
  SOURCES motion_field_cli_test.cc
  LIBS fls3d_solver)
target_include_directories(cli_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(cli_test fls3d)

fls3d_add_test(NAME import_aris_cli_test
  SOURCES import_aris_cli_test.cc
  LIBS fls3d_io)
target_include_directories(import_aris_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(import_aris_cli_test fls3d)

fls3d_add_test(NAME library_example_test
  SOURCES library_example_test.cc
  LIBS fls3d_writers fls3d_io fls3d_solver)

fls3d_add_test(NAME solve_cli_test
  SOURCES solve_cli_test.cc
  LIBS fls3d_io nlohmann_json::nlohmann_json)
target_include_directories(solve_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(solve_cli_test fls3d)

fls3d_add_test(NAME diagnose_cli_test
  SOURCES diagnose_cli_test.cc
  LIBS fls3d_io nlohmann_json::nlohmann_json)
target_include_directories(diagnose_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(diagnose_cli_test fls3d)

# motion-field --verdict writes verdict.json, which its test parses.
target_link_libraries(cli_test PRIVATE nlohmann_json::nlohmann_json)

fls3d_add_test(NAME eval_cli_test
  SOURCES eval_cli_test.cc
  LIBS fls3d_io nlohmann_json::nlohmann_json)
target_include_directories(eval_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(eval_cli_test fls3d)

fls3d_add_test(NAME label_cli_test
  SOURCES label_cli_test.cc label_readme_test.cc
  LIBS fls3d_label fls3d_io)
target_include_directories(label_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(label_cli_test fls3d)

if(FLS3D_WITH_TORCH)
  fls3d_add_test(NAME distill_cli_test
    SOURCES distill_cli_test.cc
    LIBS fls3d_io nlohmann_json::nlohmann_json
    LABEL torch)
  target_include_directories(distill_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(distill_cli_test fls3d)
endif()

# fls3d label on a real one-node Slurm cluster (slurm-wlm, munge; as root):
# `bash scripts/fls3d.sh slurm-test` runs it, `test` leaves it out. It fails
# (never skips) when Slurm cannot start.
add_test(NAME label_slurm_test
  COMMAND bash ${PROJECT_SOURCE_DIR}/tests/label_slurm_test.sh
          $<TARGET_FILE:fls3d> ${CMAKE_CURRENT_BINARY_DIR}/label_slurm_test)
set_tests_properties(label_slurm_test PROPERTIES LABELS slurm TIMEOUT 420)

# Issue 21's hostile inputs, end to end.
fls3d_add_test(NAME hostile_cli_test
  SOURCES hostile_cli_test.cc
  LIBS fls3d_io nlohmann_json::nlohmann_json)
target_include_directories(hostile_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(hostile_cli_test fls3d)

# The library as users consume it (docs/library.md): installed and found with
# find_package by examples/consumer, and added as a subproject. Label
# "install": they run cmake, so they are not in the sanitizer's unit set.
add_test(NAME install_consumer_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer_test.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 "${CMAKE_CXX_COMPILER_LAUNCHER}")
add_test(NAME subproject_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/subproject_test.sh
                 ${PROJECT_SOURCE_DIR} "${CMAKE_CXX_COMPILER_LAUNCHER}")
set_tests_properties(install_consumer_test subproject_test PROPERTIES
  LABELS install TIMEOUT 600)

# The README's layout table: no folder includes a folder above it.
add_test(NAME layering_test
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayering.cmake)
set_tests_properties(layering_test PROPERTIES LABELS unit)
