# io/: every file format of fls3d (OpenCV, nlohmann-json live here).
add_library(fls3d_io
  atomic_file.cc
  surface_ply.cc
  distill_state.cc
  elevation_map.cc
  diagnosis_outputs.cc
  motion_json.cc
  eval_outputs.cc
  frames_csv.cc
  label_manifest.cc
  label_outputs.cc
  network_outputs.cc
  npy_file.cc
  pictures.cc
  png_image.cc
  sequence.cc
  solve_outputs.cc
  sonar_json.cc
  triplet_problem.cc
  triplets_csv.cc
  motion_verdict.cc
)
target_include_directories(fls3d_io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# libpng directly for decoding: OpenCV's decoder lets libpng print its own
# messages to stderr before ours (issue 21, case 17).
find_package(PNG REQUIRED)
target_link_libraries(fls3d_io
  PUBLIC fls3d_solver fls3d_eval
  PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json PNG::PNG)
target_include_directories(fls3d_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

if(BUILD_TESTING)
  fls3d_add_test(NAME io_test
    SOURCES
      atomic_file_test.cc
      distill_state_test.cc
      eval_outputs_test.cc
      frames_csv_test.cc
      label_manifest_test.cc
      label_outputs_test.cc
      npy_file_test.cc
      pictures_test.cc
      png_image_test.cc
      sequence_test.cc
      surface_ply_test.cc
      solve_outputs_test.cc
      sonar_json_test.cc
      triplets_csv_test.cc
      motion_verdict_test.cc
    LIBS fls3d_io)
endif()

# Sound Metrics ARIS recordings and their conversion into sequences
# (issue 8, docs/aris_import.md).
add_library(fls3d_aris
  aris_beam_table.cc
  aris_beam_tables_data.cc
  aris_file.cc
  aris_import.cc
  tum_poses.cc
)
target_link_libraries(fls3d_aris PUBLIC fls3d_io fls3d_solver)

if(BUILD_TESTING)
  fls3d_add_test(NAME aris_test
    SOURCES
      aris_beam_table_test.cc
      aris_file_test.cc
      aris_import_test.cc
    LIBS fls3d_aris)
endif()
