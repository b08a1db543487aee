# datasets/: the sonar simulator and dataset recipes (issue 3).
add_library(fls3d_datasets
  albedo.cc
  dataset_generator.cc
  motion_sampler.cc
  mount.cc
  noise.cc
  random.cc
  recipe.cc
  scene.cc
  sensed_surface.cc
  sensor_noise.cc
  sonar_renderer.cc
  terrain.cc
)
target_include_directories(fls3d_datasets PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fls3d_datasets
  PUBLIC fls3d_io fls3d_solver fls3d_util
  PRIVATE nlohmann_json::nlohmann_json)

if(BUILD_TESTING)
  fls3d_add_test(NAME datasets_test
    SOURCES
      dataset_generator_test.cc
      noise_test.cc
      recipe_test.cc
      sensed_surface_test.cc
      sonar_renderer_test.cc
      warp_consistency_test.cc
    LIBS fls3d_datasets fls3d_io fls3d_eval)
endif()
