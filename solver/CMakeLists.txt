# solver/: the maths of fls3d. Eigen and Ceres only: no OpenCV, no files.
add_library(fls3d_solver
  elevation_problem.cc
  frame_verdict.cc
  elevation_diagnosis.cc
  elevation_objective.cc
  elevation_objective_motion.cc
  elevation_pyramid.cc
  ceres_options.cc
  elevation_solver.cc
  elevation_sweep.cc
  gain_field.cc
  photometric_fit.cc
  inverse_warp.cc
  motion_block.cc
  motion_data_cost.cc
  motion_field.cc
  motion_field_sweep.cc
  motion_posterior.cc
  motion_prior_weight.cc
  pixel_data_cost.cc
  rigid_motion.cc
  sonar_model.cc
  speckle_filter.cc
  warp_cache.cc
  residual_noise.cc
  warp_cache_motion.cc
  selected_inversion.cc
  motion_observability.cc
)
target_include_directories(fls3d_solver PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fls3d_solver PUBLIC fls3d_util Ceres::ceres Eigen3::Eigen)

if(BUILD_TESTING)
  fls3d_add_test(NAME solver_test
    SOURCES
      bilinear_sampler_test.cc
      elevation_diagnosis_test.cc
      elevation_objective_test.cc
      residual_noise_test.cc
      elevation_pyramid_test.cc
      elevation_solver_test.cc
      elevation_sweep_test.cc
      gain_field_test.cc
      inverse_warp_test.cc
      motion_field_test.cc
      motion_refinement_test.cc
      photometric_cost_test.cc
      photometric_fit_test.cc
      pixel_data_cost_test.cc
      robust_l1_test.cc
      rigid_motion_test.cc
      smoothness_cost_test.cc
      sonar_model_test.cc
      speckle_filter_test.cc
      ssim_cost_test.cc
      unknown_index_test.cc
      warp_cache_test.cc
    LIBS fls3d_solver)
  fls3d_add_test(NAME solver_diagnostics_test
    SOURCES
      selected_inversion_test.cc
      motion_observability_test.cc
    LIBS fls3d_solver)
endif()
