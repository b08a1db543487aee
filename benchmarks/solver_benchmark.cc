// The solver issue's speed goal: one triplet end to end (load, initialize,
// refine, write) at 128x32, 256x64, 512x128 and 1024x256 (how the cost grows
// with the pixels, docs/speed.md), with where the time goes (sweep, Jacobian
// evaluation, linear solve) and the peak RSS.
//
//   build/benchmarks/bench_solver [--benchmark_filter=512]
//
// Each size renders one noise-free w_x triplet of the w_x recipe once (not
// timed) into a temporary folder (bench_sequence.h).
#include <benchmark/benchmark.h>
#include <glog/logging.h>
#include <sys/resource.h>

#include <chrono>
#include <filesystem>

#include "benchmarks/bench_sequence.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_solver.h"
#include "writers/solve_outputs.h"

namespace fls3d {
namespace {

double PeakRssMiB() {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // Linux: KiB
}

void BM_SolveTriplet(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const int cols = static_cast<int>(state.range(1));
  const std::string& folder = SimulatedWxSequence(rows, cols);
  const std::string output = folder + "_out";
  std::filesystem::create_directories(output);
  SolveSummary summary;
  ElevationErrorStats stats;
  double sweep = 0, jacobian = 0, linear = 0, iterations = 0, pyramid = 0,
         solve = 0, write = 0;
  for (auto _ : state) {
    std::string error;
    Sequence sequence;
    CHECK(LoadSequence(folder, &sequence, &error)) << error;
    const SonarModel sonar(sequence.sonar);
    TripletData data;
    CHECK(LoadTripletData(sequence, sequence.triplets[0], sonar, &data, &error))
        << error;
    ElevationSolution solution;
    const auto t0 = std::chrono::steady_clock::now();
    CHECK(SolveElevation(ElevationSolverOptions(), data.problem, &solution,
                         &summary, &error))
        << error;
    const auto t1 = std::chrono::steady_clock::now();
    CHECK(WriteSolveOutputs(output, sequence.triplets[0].target, sonar,
                            data.problem.target, solution, summary,
                            &data.truth_elevation_rad, ElevationSolverOptions(),
                            &error))
        << error;
    const auto t2 = std::chrono::steady_clock::now();
    solve += std::chrono::duration<double>(t1 - t0).count();
    write += std::chrono::duration<double>(t2 - t1).count();
    pyramid += summary.pyramid_seconds;
    stats = CompareElevation(solution.elevation_rad, data.truth_elevation_rad);
    sweep += summary.sweep_seconds;
    jacobian += summary.jacobian_seconds;
    linear += summary.linear_solver_seconds;
    iterations += summary.iterations;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["mae_rad"] = stats.mae_rad;
  state.counters["sweep_s"] = sweep / n;
  state.counters["jacobian_s"] = jacobian / n;
  state.counters["linear_solver_s"] = linear / n;
  state.counters["iterations"] = iterations / n;
  state.counters["pyramid_s"] = pyramid / n;
  state.counters["solve_s"] = solve / n;
  state.counters["write_s"] = write / n;
  state.counters["peak_rss_MiB"] = PeakRssMiB();
}
BENCHMARK(BM_SolveTriplet)
    ->Args({128, 32})
    ->Args({256, 64})
    ->Args({512, 128})
    ->Args({1024, 256})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

}  // namespace
}  // namespace fls3d

BENCHMARK_MAIN();
