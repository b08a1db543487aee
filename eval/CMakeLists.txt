# eval/: the paper's evaluation metrics (Eq. 18-19, f-score). Eigen,
# nanoflann and solver/ only: no file I/O (writers/eval_outputs.h writes them).
add_library(fls3d_eval
  cloud_metrics.cc
  elevation_error.cc
  frame_metrics.cc
  point_cloud.cc
  surface_polylines.cc
  sigma_calibration.cc
)
target_include_directories(fls3d_eval PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fls3d_eval
  PUBLIC fls3d_solver Eigen3::Eigen
  PRIVATE nanoflann::nanoflann)

if(BUILD_TESTING)
  fls3d_add_test(NAME eval_test
    SOURCES
      cloud_metrics_test.cc
      elevation_error_test.cc
      frame_metrics_test.cc
      point_cloud_test.cc
      surface_metrics_test.cc
      sigma_calibration_test.cc
    LIBS fls3d_eval)
endif()
