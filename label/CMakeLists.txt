# label/: pseudo-labels at dataset scale (issue 7): label one frame, a pool of
# workers over a sequence, shards and their merge, progress, and the label
# output's own records: manifest.csv and resume rules (label_manifest.h), the
# per-frame files (label_outputs.h).
add_library(fls3d_label
  label_fingerprint.cc
  label_frame.cc
  label_manifest.cc
  label_outputs.cc
  label_merge.cc
  label_run.cc
  openmp_limit.cc
  shard.cc
)
target_include_directories(fls3d_label PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fls3d_label
  PUBLIC fls3d_writers fls3d_io fls3d_solver Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)

if(BUILD_TESTING)
  fls3d_add_test(NAME label_test
    SOURCES
      label_fingerprint_test.cc
      label_frame_test.cc
      label_manifest_test.cc
      label_outputs_test.cc
      label_merge_test.cc
      label_run_test.cc
      shard_test.cc
    LIBS fls3d_label fls3d_io)
endif()
