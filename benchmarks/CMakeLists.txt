# Google Benchmark programs (BUILD_BENCHMARKS=ON).
fls3d_add_benchmark(NAME bench_simulator
  SOURCES simulator_benchmark.cc
  LIBS fls3d_datasets)

fls3d_add_benchmark(NAME bench_solver
  SOURCES solver_benchmark.cc
  LIBS fls3d_datasets fls3d_io fls3d_solver)
target_compile_definitions(bench_solver PRIVATE
  FLS3D_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

fls3d_add_benchmark(NAME bench_selected_inversion
  SOURCES selected_inversion_benchmark.cc
  LIBS fls3d_solver)
