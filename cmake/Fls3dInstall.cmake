# The library side of fls3d (docs/library.md): targets fls3d::<component> in
# the build tree (ALIAS) and in an installed tree (fls3dConfig.cmake), the
# public headers under <prefix>/include/fls3d/, the libraries and the fls3d
# command.
#
# The public API is the headers listed here, and only those are installed
# (as Ceres installs include/ceres/ and keeps internal/ceres/ to itself):
# the README's library example and what its headers include. Everything else
# in the source folders (cost functors, warp caches, test helpers) is
# internal and may change without notice. tests/install_consumer_test.sh
# checks that every installed header's includes are installed too, so a
# public header that starts to include an internal one fails a test.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# fls3d_public_library(<target> <component> HEADERS <folder/header.h>...
#                      [INTERNAL_HEADERS <folder/header.h>...])
# INTERNAL_HEADERS are installed only because public headers include them
# (as Ceres installs include/ceres/internal/): not API, see docs/library.md.
function(fls3d_public_library target component)
  cmake_parse_arguments(ARG "" "" "HEADERS;INTERNAL_HEADERS" ${ARGN})
  add_library(fls3d::${component} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${component})
  set_property(GLOBAL APPEND PROPERTY FLS3D_EXPORTED_TARGETS ${target})
  set_property(GLOBAL APPEND PROPERTY FLS3D_COMPONENTS ${component})
  foreach(header IN LISTS ARG_HEADERS ARG_INTERNAL_HEADERS)
    get_filename_component(folder ${header} DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/${header}
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fls3d/${folder}
            COMPONENT fls3d_development)
  endforeach()
endfunction()

# util/ has no public header: exported only because the static libraries
# above it link it.
fls3d_public_library(fls3d_util util)
fls3d_public_library(fls3d_solver solver HEADERS
  solver/elevation_diagnosis.h
  solver/elevation_problem.h
  solver/elevation_solver.h
  solver/elevation_sweep.h
  solver/frame_verdict.h
  solver/image.h
  solver/mask.h
  solver/motion_field.h
  solver/motion_field_sweep.h
  solver/motion_observability.h
  solver/rigid_motion.h
  solver/scalar.h
  solver/sonar_model.h
  INTERNAL_HEADERS  # what elevation_solver.h includes for its members
  solver/bilinear_sampler.h
  solver/gain_field.h
  solver/inverse_warp.h
  solver/motion_block.h
  solver/photometric_fit.h
  solver/warp_cache.h)
fls3d_public_library(fls3d_eval eval HEADERS
  eval/cloud_metrics.h
  eval/elevation_error.h
  eval/frame_metrics.h
  eval/point_cloud.h
  eval/sigma_calibration.h
  eval/surface_polylines.h)
fls3d_public_library(fls3d_io io HEADERS
  io/atomic_file.h
  io/frames_csv.h
  io/npy_file.h
  io/pictures.h
  io/png_image.h
  io/sequence.h
  io/sonar_json.h
  io/surface_ply.h
  io/triplet_problem.h
  io/triplets_csv.h)
fls3d_public_library(fls3d_aris aris HEADERS
  aris/aris_beam_table.h
  aris/aris_file.h
  aris/aris_import.h
  aris/tum_poses.h)
fls3d_public_library(fls3d_writers writers HEADERS
  writers/diagnosis_outputs.h
  writers/eval_outputs.h
  writers/motion_verdict.h
  writers/solve_outputs.h)
fls3d_public_library(fls3d_datasets datasets HEADERS
  datasets/albedo.h
  datasets/dataset_generator.h
  datasets/motion_sampler.h
  datasets/mount.h
  datasets/noise.h
  datasets/random.h
  datasets/recipe.h
  datasets/scene.h
  datasets/sensor_noise.h
  datasets/sonar_renderer.h
  datasets/terrain.h)
fls3d_public_library(fls3d_label label HEADERS
  label/label_frame.h
  label/label_manifest.h
  label/label_merge.h
  label/label_outputs.h
  label/label_run.h
  label/shard.h)

if(NOT FLS3D_INSTALL)
  return()
endif()

set(FLS3D_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fls3d)
get_property(fls3d_targets GLOBAL PROPERTY FLS3D_EXPORTED_TARGETS)
get_property(FLS3D_COMPONENTS GLOBAL PROPERTY FLS3D_COMPONENTS)
install(TARGETS ${fls3d_targets} EXPORT fls3dTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT fls3d_development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT fls3d_runtime
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fls3d)
install(TARGETS fls3d RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        COMPONENT fls3d_runtime)
install(EXPORT fls3dTargets NAMESPACE fls3d:: DESTINATION ${FLS3D_CMAKE_DIR}
        COMPONENT fls3d_development)
configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/fls3dConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fls3dConfig.cmake
  INSTALL_DESTINATION ${FLS3D_CMAKE_DIR})
# 0.x: a minor version may break the API, so only the same minor matches.
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/fls3dConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fls3dConfig.cmake
              ${PROJECT_BINARY_DIR}/fls3dConfigVersion.cmake
        DESTINATION ${FLS3D_CMAKE_DIR} COMPONENT fls3d_development)
