# Google Benchmark programs (BUILD_BENCHMARKS=ON).
fls3d_add_benchmark(NAME bench_simulator
  SOURCES simulator_benchmark.cc
  LIBS fls3d_datasets)
