// fls3d solve: the per-frame elevation map of every selected triplet of a
// sequence folder (solver/elevation_solver.h), written with FORMAT.md names.
#include <gflags/gflags.h>

#include <iostream>

#include "apps/command.h"
#include "apps/flag_options.h"
#include "apps/flags.h"
#include "io/atomic_file.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_solver.h"
#include "writers/solve_outputs.h"

namespace fls3d {

namespace {
constexpr char kName[] = "solve";
}  // namespace

int RunSolve(int /*argc*/, char** /*argv*/) {
  ElevationSolverOptions options;
  std::string error;
  if (!RequireFlags({"dataset", "output"}, &error) ||
      !SolverOptionsFromFlags(&options, &error)) {
    return ReportError(kName, error);
  }
  Sequence sequence;
  std::vector<Triplet> triplets;
  if (!LoadSequence(FLAGS_dataset, &sequence, &error) ||
      !SelectTriplets(sequence, FLAGS_frame, &triplets, &error)) {
    return ReportError(kName, error);
  }
  const SonarModel sonar(sequence.sonar);
  if (!MakeDirectories(FLAGS_output, &error)) return ReportError(kName, error);
  int failures = 0;
  for (const Triplet& triplet : triplets) {
    TripletData data;
    ElevationSolution solution;
    SolveSummary summary;
    if (!LoadTripletData(sequence, triplet, sonar, &data, &error) ||
        !SolveElevation(options, data.problem, &solution, &summary, &error) ||
        !WriteSolveOutputs(FLAGS_output, triplet.target, sonar,
                           data.problem.target, solution, summary,
                           data.has_truth ? &data.truth_elevation_rad : nullptr,
                           options, &error,
                           data.true_motion_correction.empty()
                               ? nullptr
                               : &data.true_motion_correction)) {
      ReportFrameError(kName, triplet.target, error);
      ++failures;
      continue;
    }
    std::cout << triplet.target << ": " << summary.BriefReport();
    if (data.has_truth) {
      const ElevationErrorStats stats =
          CompareElevation(solution.elevation_rad, data.truth_elevation_rad);
      if (stats.num_pixels > 0) {
        std::cout << "; MAE " << stats.mae_rad << " rad over "
                  << stats.num_pixels << " pixels with ground truth";
      } else {
        std::cout << "; MAE undefined: none of the " << stats.num_truth_pixels
                  << " pixels with finite ground truth has an estimate";
      }
    }
    if (!solution.source_from_target.empty()) {
      std::cout << "; the motions' uncertainty implies an elevation error of "
                << solution.motion_elevation_error.mean_abs_error_rad
                << " rad (expected MAE)";
    }
    std::cout << std::endl;
    if (summary.fit.poor) {
      std::cout << "warning: frame " << triplet.target
                << ": the photometric model explains the data poorly "
                   "(residual scale "
                << summary.fit.scale_ratio << "x the noise floor, "
                << 100.0 * summary.fit.flat_share
                << "% of pixels no better than a flat map); do not trust "
                   "this elevation map"
                << std::endl;
    }
  }
  return FramesExitCode(failures);
}

}  // namespace fls3d
