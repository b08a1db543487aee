# apps/: the thin `fls3d` command-line front end. Everything but main() is
# an object library, so that apps/command_test.cc sees the command table
# and every flag exactly as the binary does.
add_library(fls3d_cli OBJECT
  command.cc
  commands.cc
  diagnose_command.cc
  eval_command.cc
  filter_command.cc
  flag_bounds.cc
  flag_errors.cc
  flag_options.cc
  flags.cc
  frame_solution.cc
  import_aris_command.cc
  label_command.cc
  motion_field_command.cc
  simulate_command.cc
  solve_command.cc
)
target_link_libraries(fls3d_cli PUBLIC fls3d_datasets fls3d_aris fls3d_writers fls3d_io fls3d_solver gflags)
target_link_libraries(fls3d_cli PUBLIC fls3d_eval)
target_link_libraries(fls3d_cli PUBLIC fls3d_label)
if(FLS3D_WITH_TORCH)
  target_sources(fls3d_cli PRIVATE distill_command.cc infer_command.cc)
  target_compile_definitions(fls3d_cli PUBLIC FLS3D_WITH_TORCH)
  target_link_libraries(fls3d_cli PUBLIC fls3d_distill)
endif()

# The allocator of the programs (not of the libraries or the Python
# module): jemalloc, its settings in apps/jemalloc_config.cc.
add_library(fls3d_allocator INTERFACE)
if(FLS3D_LINK_JEMALLOC)
  target_sources(fls3d_allocator INTERFACE
    ${CMAKE_CURRENT_SOURCE_DIR}/jemalloc_config.cc)
  target_link_libraries(fls3d_allocator INTERFACE PkgConfig::JEMALLOC)
endif()

add_executable(fls3d main.cc)
target_link_libraries(fls3d PRIVATE fls3d_cli fls3d_allocator)

if(BUILD_TESTING)
  fls3d_add_test(NAME command_test
    SOURCES command_test.cc
    LIBS fls3d_cli)
endif()
