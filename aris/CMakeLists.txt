# aris/: Sound Metrics ARIS recordings and their conversion into sequences
# (issue 8, docs/aris_import.md): the .aris reader, the beam tables (compiled
# in), TUM poses and the import.
add_library(fls3d_aris
  aris_beam_table.cc
  aris_beam_tables_data.cc
  aris_file.cc
  aris_import.cc
  tum_poses.cc
)
target_include_directories(fls3d_aris PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fls3d_aris PUBLIC fls3d_io fls3d_solver)

if(BUILD_TESTING)
  fls3d_add_test(NAME aris_test
    SOURCES
      aris_beam_table_test.cc
      aris_file_test.cc
      aris_import_test.cc
    LIBS fls3d_aris)
endif()
