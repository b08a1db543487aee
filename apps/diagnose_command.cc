// fls3d diagnose: the observability of every selected triplet's elevation
// (solver/elevation_diagnosis.h): σ_data and posterior σ maps, the effective
// rank, the observable fraction and the degenerate verdict, with FORMAT.md's
// NAME.diagnosis.json.
#include <gflags/gflags.h>

#include <iostream>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/frame_solution.h"
#include "apps/motion_flags.h"
#include "io/atomic_file.h"
#include "io/elevation_map.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_diagnosis.h"
#include "solver/motion_observability.h"
#include "writers/diagnosis_outputs.h"

DEFINE_string(solution, "",
              "Folder of an earlier `fls3d solve` (NAME.elevation.npy); "
              "empty = solve each triplet now with the solver's defaults.");
DEFINE_double(observable_sigma_fraction, 0.2,
              "A pixel is observable when sigma_data < this x aperture.");
DEFINE_double(degenerate_below, 0.02,
              "Verdict 'degenerate' below this observable fraction.");
DEFINE_double(effective_from, 0.25,
              "Verdict 'effective' from this observable fraction ('weak' "
              "between).");
DEFINE_bool(posterior, true,
            "Also the posterior sigma of the full problem (selected "
            "inversion).");

namespace fls3d {

DiagnosisOptions DiagnosisOptionsFromFlags() {
  DiagnosisOptions options;
  options.observable_sigma_fraction = FLAGS_observable_sigma_fraction;
  options.degenerate_below = FLAGS_degenerate_below;
  options.effective_from = FLAGS_effective_from;
  options.posterior = FLAGS_posterior;
  return options;
}

namespace {
constexpr char kName[] = "diagnose";

// --refine_motion: solves with the motions refined, then diagnoses the
// elevation with them in place of the navigation's (the elevation's
// diagnosis holds the motions fixed; their own σ come from the joint
// Hessian, solver/motion_posterior.h).
bool SolveWithMotion(const ElevationSolverOptions& options, TripletData* data,
                     ElevationSolution* solution, Image* elevation_rad,
                     std::string* error) {
  SolveSummary summary;
  if (!SolveElevation(options, data->problem, solution, &summary, error)) {
    return false;
  }
  for (size_t s = 0; s < data->problem.sources.size(); ++s) {
    data->problem.sources[s].source_from_target =
        solution->source_from_target[s];
  }
  *elevation_rad = solution->elevation_rad;
  return true;
}

// Per source, the components the images fixed (posterior σ < half the
// prior's).
void PrintFixedComponents(const ElevationSolution& refined) {
  const char* names[] = {"wx", "wy", "wz", "tx", "ty", "tz"};
  for (size_t s = 0; s < refined.motion_posterior.size(); ++s) {
    std::cout << "; source " << s << " motion fixed by the images:";
    bool any = false;
    for (int k = 0; k < 6; ++k) {
      if (!refined.motion_posterior[s].fixed_by_images[k]) continue;
      std::cout << " " << names[k];
      any = true;
    }
    if (!any) std::cout << " none";
  }
}

}  // namespace

int RunDiagnose(int /*argc*/, char** /*argv*/) {
  if (FLAGS_dataset.empty()) return ReportError(kName, "--dataset is required");
  if (FLAGS_output.empty()) return ReportError(kName, "--output is required");
  const DiagnosisOptions options = DiagnosisOptionsFromFlags();
  std::string error;
  if (!options.Check(&error)) return ReportError(kName, "flag --" + error);
  ElevationSolverOptions solver_options;
  solver_options.num_threads = ThreadsFromFlag(FLAGS_threads);
  if (FLAGS_refine_motion && !FLAGS_solution.empty()) {
    return ReportError(kName,
                       "--refine_motion solves each triplet now; it cannot "
                       "take --solution");
  }
  ApplyMotionFlags(&solver_options);
  if (!solver_options.Check(&error)) {
    return ReportError(kName, "flag --" + error);
  }
  // The elevation's diagnosis at the refined motions, held fixed.
  ElevationSolverOptions fixed_motion_options = solver_options;
  fixed_motion_options.refine_motion = false;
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
    Image elevation;
    ElevationDiagnosis diagnosis, at_truth;
    DiagnosisContext context;
    SigmaCalibration calibration;
    ElevationSolution refined;
    bool ok = LoadTripletData(sequence, triplet, sonar, &data, &error) &&
              (FLAGS_refine_motion
                   ? SolveWithMotion(solver_options, &data, &refined,
                                     &elevation, &error)
                   : FrameSolution(solver_options, FLAGS_solution,
                                   triplet.target, data, &elevation, &error)) &&
              DiagnoseElevation(options, fixed_motion_options, data.problem,
                                elevation, &diagnosis, &error);
    if (FLAGS_refine_motion) context.refined = &refined;
    // A truth map without a finite pixel has nothing to diagnose at or to
    // calibrate against; like filter and label, it is accepted (issue 21,
    // case 11), and the calibration is said to be undefined.
    const bool truth_pixels =
        data.has_truth && CountFinitePixels(data.truth_elevation_rad) > 0;
    if (ok && truth_pixels) {
      DiagnosisOptions truth_options = options;
      truth_options.posterior = false;
      ok = DiagnoseElevation(truth_options, fixed_motion_options, data.problem,
                             data.truth_elevation_rad, &at_truth, &error);
      context.at_truth = &at_truth;
      if (options.posterior) {
        calibration = CalibrateSigma(elevation, data.truth_elevation_rad,
                                     diagnosis.sigma_rad);
        context.calibration = &calibration;
      }
    }
    if (ok) {
      diagnosis.verdict = VerdictWithFit(
          diagnosis.verdict, FrameFit(solver_options, data.problem, elevation));
      context.motions = AnalyzeSourceMotions(data.problem);
      ok = WriteDiagnosisOutputs(FLAGS_output, triplet.target, sonar, options,
                                 diagnosis, context, &error);
    }
    if (!ok) {
      std::cerr << "fls3d diagnose: error: frame " << triplet.target << ": "
                << error << std::endl;
      ++failures;
      continue;
    }
    std::cout << triplet.target << ": " << ToString(diagnosis.verdict)
              << ", observable fraction " << diagnosis.observable_fraction
              << " (sigma_data < " << diagnosis.sigma_threshold_rad
              << " rad), effective rank " << diagnosis.effective_rank << " of "
              << diagnosis.num_solved_pixels << ", median sigma "
              << diagnosis.median_sigma_rad << " rad";
    if (context.calibration != nullptr) {
      std::cout << "; error within 2 sigma for "
                << 100.0 * calibration.within_2_sigma << "% of "
                << calibration.num_pixels << " pixels, rms of error/sigma "
                << calibration.rms_z;
    } else if (data.has_truth && !truth_pixels) {
      std::cout << "; calibration undefined: the ground truth has no finite "
                   "pixel";
    }
    if (context.refined != nullptr) PrintFixedComponents(refined);
    std::cout << "; " << diagnosis.total_seconds << " s" << std::endl;
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace fls3d
