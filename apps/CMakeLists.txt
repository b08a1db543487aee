# apps/: the thin `fls3d` command-line front end.
add_executable(fls3d
  command.cc
  commands.cc
  common_flags.cc
  diagnose_command.cc
  filter_command.cc
  flag_bounds.cc
  frame_solution.cc
  import_aris_command.cc
  label_command.cc
  main.cc
  model_flag.cc
  motion_field_command.cc
  motion_flags.cc
  simulate_command.cc
  solve_command.cc
  eval_command.cc
)
target_link_libraries(fls3d PRIVATE fls3d_datasets fls3d_aris fls3d_writers fls3d_io fls3d_solver gflags)
target_link_libraries(fls3d PRIVATE fls3d_eval)
target_link_libraries(fls3d PRIVATE fls3d_label)
if(FLS3D_WITH_TORCH)
  target_sources(fls3d PRIVATE distill_command.cc infer_command.cc)
  target_compile_definitions(fls3d PRIVATE FLS3D_WITH_TORCH)
  target_link_libraries(fls3d PRIVATE fls3d_distill)
endif()
