# Google Benchmark programs (BUILD_BENCHMARKS=ON).
fls3d_add_benchmark(NAME bench_simulator
  SOURCES simulator_benchmark.cc
  LIBS fls3d_datasets)

fls3d_add_benchmark(NAME bench_solver
  SOURCES solver_benchmark.cc
  LIBS fls3d_datasets fls3d_writers fls3d_io fls3d_solver)
target_compile_definitions(bench_solver PRIVATE
  FLS3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

fls3d_add_benchmark(NAME bench_selected_inversion
  SOURCES selected_inversion_benchmark.cc
  LIBS fls3d_solver)

# Warp, cost and Jacobian evaluation, evaluation metrics (issue 6).
fls3d_add_benchmark(NAME bench_micro
  SOURCES micro_benchmark.cc
  LIBS fls3d_datasets fls3d_io fls3d_eval fls3d_solver)
target_compile_definitions(bench_micro PRIVATE
  FLS3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The paper's Table II: simulate, solve and evaluate the six basic motions
# (a plain program: one timed run of the pipeline, a table as its result).
add_executable(table2 table2.cc)
target_link_libraries(table2 PRIVATE fls3d_datasets fls3d_writers fls3d_io fls3d_eval
  fls3d_solver gflags)
target_compile_definitions(table2 PRIVATE
  FLS3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The objective's two block layouts side by side (issue 13).
add_executable(block_layout block_layout.cc)
target_link_libraries(block_layout PRIVATE fls3d_io fls3d_eval fls3d_solver
  gflags)

# The photometric robustness matrix (issue 14): default vs previous solver
# defaults on simulated brightness effects.
add_executable(robustness_matrix robustness_matrix.cc)
target_link_libraries(robustness_matrix PRIVATE fls3d_datasets fls3d_io
  fls3d_eval fls3d_solver gflags)
target_compile_definitions(robustness_matrix PRIVATE
  FLS3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# fls3d diagnose's speed goal (issue 5): <= 3 s at 512x128.
fls3d_add_benchmark(NAME bench_diagnosis
  SOURCES diagnosis_benchmark.cc
  LIBS fls3d_datasets fls3d_writers fls3d_io fls3d_solver)
target_compile_definitions(bench_diagnosis PRIVATE
  FLS3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

fls3d_add_benchmark(NAME bench_label
  SOURCES label_benchmark.cc
  LIBS fls3d_datasets fls3d_label)
target_compile_definitions(bench_label PRIVATE
  FLS3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The distilled network against the solver per frame (issue 9; optional).
if(FLS3D_WITH_TORCH)
  fls3d_add_benchmark(NAME bench_network
    SOURCES network_benchmark.cc
    LIBS fls3d_distill fls3d_datasets fls3d_io fls3d_solver)
  target_compile_definitions(bench_network PRIVATE
    FLS3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Issue 16: elevation MAE against navigation noise, with and without
# refine_motion (a plain program printing a Markdown table).
add_executable(motion_noise_table motion_noise_table.cc)
target_link_libraries(motion_noise_table PRIVATE fls3d_datasets fls3d_io
  fls3d_eval fls3d_solver gflags)
target_compile_definitions(motion_noise_table PRIVATE
  FLS3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
