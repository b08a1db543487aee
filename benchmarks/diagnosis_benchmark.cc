// The diagnostics issue's speed goal: `fls3d diagnose` on a 512x128 triplet
// (diagnosis at the solution with the posterior σ, at the truth without,
// and the outputs written) in at most 3 s; also at 128x32 and 256x64, with
// where the time goes (linearization, selected inversion, the scales'
// discrepancy).
//
//   build-bench/benchmarks/bench_diagnosis [--benchmark_filter=512]
//
// The triplet is solved once, untimed, as `diagnose --solution` would read.
#include <benchmark/benchmark.h>
#include <glog/logging.h>

#include <chrono>
#include <filesystem>

#include "benchmarks/bench_sequence.h"
#include "solver/elevation_diagnosis.h"
#include "solver/elevation_solver.h"
#include "writers/diagnosis_outputs.h"

namespace fls3d {
namespace {

void BM_DiagnoseTriplet(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const int cols = static_cast<int>(state.range(1));
  const std::string& folder = SimulatedWxSequence(rows, cols);
  const std::string output = folder + "_diagnosis";
  std::filesystem::create_directories(output);
  const std::unique_ptr<LoadedTriplet> loaded = LoadFirstTriplet(folder);
  const ElevationProblemData& problem = loaded->data.problem;
  const ElevationSolverOptions solver_options;
  ElevationSolution solution;
  SolveSummary summary;
  std::string error;
  CHECK(SolveElevation(solver_options, problem, &solution, &summary, &error))
      << error;
  const DiagnosisOptions options;
  DiagnosisOptions truth_options = options;
  truth_options.posterior = false;
  ElevationDiagnosis diagnosis, at_truth;
  SigmaCalibration calibration;
  double evaluate = 0, inversion = 0, discrepancy = 0;
  for (auto _ : state) {
    CHECK(DiagnoseElevation(options, solver_options, problem,
                            solution.elevation_rad, &diagnosis, &error))
        << error;
    CHECK(DiagnoseElevation(truth_options, solver_options, problem,
                            loaded->data.truth_elevation_rad, &at_truth,
                            &error))
        << error;
    calibration =
        CalibrateSigma(solution.elevation_rad, loaded->data.truth_elevation_rad,
                       diagnosis.sigma_rad);
    DiagnosisContext context;
    context.at_truth = &at_truth;
    context.calibration = &calibration;
    CHECK(WriteDiagnosisOutputs(output, "bench", *loaded->sonar, options,
                                diagnosis, context, &error))
        << error;
    evaluate += diagnosis.evaluate_seconds;
    inversion += diagnosis.inversion_seconds;
    discrepancy += diagnosis.scale_discrepancy_seconds;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["evaluate_s"] = evaluate / n;
  state.counters["inversion_s"] = inversion / n;
  state.counters["scale_discrepancy_s"] = discrepancy / n;
  state.counters["factor_nnz"] = static_cast<double>(diagnosis.factor_nonzeros);
  state.counters["observable"] = diagnosis.observable_fraction;
  state.counters["within_2_sigma"] = calibration.within_2_sigma;
}
BENCHMARK(BM_DiagnoseTriplet)
    ->Args({128, 32})
    ->Args({256, 64})
    ->Args({512, 128})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace
}  // namespace fls3d

BENCHMARK_MAIN();
