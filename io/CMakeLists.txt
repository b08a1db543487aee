# io/: the file formats of fls3d: sonar.json, the CSVs, PNG, npy, PLY,
# sequence folders, atomic writes (OpenCV, libpng, nlohmann-json live here).
add_library(fls3d_io
  atomic_file.cc
  csv_table.cc
  surface_ply.cc
  elevation_map.cc
  json_int.cc
  motion_json.cc
  frames_csv.cc
  npy_file.cc
  pictures.cc
  png_encoder.cc
  png_image.cc
  sequence.cc
  sonar_json.cc
  triplet_problem.cc
  triplets_csv.cc
)
target_include_directories(fls3d_io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# libpng directly for decoding and encoding: OpenCV's decoder lets libpng
# print its own messages to stderr before ours (issue 21, case 17), and its
# imgcodecs module loads GDAL's ~150 shared libraries at every start.
find_package(PNG REQUIRED)
target_link_libraries(fls3d_io
  PUBLIC fls3d_solver fls3d_eval
  PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json PNG::PNG)
target_include_directories(fls3d_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

if(BUILD_TESTING)
  fls3d_add_test(NAME io_test
    SOURCES
      atomic_file_test.cc
      csv_table_test.cc
      frames_csv_test.cc
      json_int_test.cc
      npy_file_test.cc
      pictures_test.cc
      png_encoder_test.cc
      png_image_test.cc
      sequence_test.cc
      surface_ply_test.cc
      sonar_json_test.cc
      triplets_csv_test.cc
      triplet_problem_test.cc
    LIBS fls3d_io PNG::PNG)
endif()
