# writers/: what each command writes (reports, maps, pictures, summaries),
# built from io/'s formats: solve, diagnose, eval, infer and
# motion-field --verdict. `fls3d label` writes through the solve and
# diagnose writers, so label/ sits above this folder.
add_library(fls3d_writers
  diagnosis_outputs.cc
  eval_outputs.cc
  motion_picture.cc
  motion_verdict.cc
  network_outputs.cc
  solve_outputs.cc
)
target_include_directories(fls3d_writers PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fls3d_writers
  PUBLIC fls3d_io fls3d_eval fls3d_solver
  PRIVATE nlohmann_json::nlohmann_json)

if(BUILD_TESTING)
  fls3d_add_test(NAME writers_test
    SOURCES
      eval_outputs_test.cc
      motion_verdict_test.cc
      solve_outputs_test.cc
    LIBS fls3d_writers)
endif()
