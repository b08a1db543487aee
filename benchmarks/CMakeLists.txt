# Google Benchmark programs (BUILD_BENCHMARKS=ON).
