// fls3d diagnose: the observability of every selected triplet's elevation
// (solver/elevation_diagnosis.h): σ_data and posterior σ maps, the effective
// rank, the observable fraction and the degenerate verdict, with FORMAT.md's
// NAME.diagnosis.json.
#include <gflags/gflags.h>

#include <iostream>

#include "apps/command.h"
#include "apps/flag_options.h"
#include "apps/flags.h"
#include "apps/frame_solution.h"
#include "io/atomic_file.h"
#include "io/elevation_map.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_diagnosis.h"
#include "solver/motion_observability.h"
#include "writers/diagnosis_outputs.h"

namespace fls3d {

namespace {
constexpr char kName[] = "diagnose";

// --refine_motion: solves with the motions refined, then diagnoses the
// elevation with them in place of the navigation's (the elevation's
// diagnosis holds the motions fixed; their own σ come from the joint
// Hessian, solver/motion_posterior.h).
bool SolveWithMotion(const ElevationSolverOptions& options, TripletData* data,
                     ElevationSolution* solution, Image* elevation_rad,
                     PhotometricFit* fit, std::string* error) {
  SolveSummary summary;
  if (!SolveElevation(options, data->problem, solution, &summary, error)) {
    return false;
  }
  *fit = summary.fit;  // judged with the refined motions
  UseRefinedMotions(*solution, &data->problem);
  *elevation_rad = solution->elevation_rad;
  return true;
}

// Per source, the components the images fixed (posterior σ < half the
// prior's).
void PrintFixedComponents(const ElevationSolution& refined) {
  for (size_t s = 0; s < refined.motion_posterior.size(); ++s) {
    std::cout << "; source " << s << " motion fixed by the images:";
    bool any = false;
    for (int k = 0; k < 6; ++k) {
      if (!refined.motion_posterior[s].fixed_by_images[k]) continue;
      std::cout << " " << MotionComponentName(k);
      any = true;
    }
    if (!any) std::cout << " none";
  }
}

// A warning when the motions' remaining uncertainty (mostly the navigation
// prior's, along the directions the images cannot see) implies a larger
// elevation error than the images' own median σ: then the navigation, not
// the images, limits the map (issue 16; docs/motion_refinement.md).
void WarnIfNavigationLimits(const std::string& name,
                            const ElevationSolution& refined,
                            double median_sigma_rad) {
  const ElevationErrorFromMotion& e = refined.motion_elevation_error;
  if (!(e.mean_abs_error_rad > median_sigma_rad)) return;
  std::cout << "warning: frame " << name
            << ": the navigation limits this elevation map: the motions' "
               "remaining uncertainty implies an elevation error of "
            << e.mean_abs_error_rad << " rad (expected MAE; mostly "
            << MotionComponentName(DominantComponent(e)) << "), "
            << e.mean_abs_error_rad / median_sigma_rad
            << "x the images' median sigma; only better navigation lowers it "
               "(its sigma: --motion_prior_rot_deg, --motion_prior_trans_m "
               "or frames.csv's per-frame sigma)"
            << std::endl;
}

// One triplet's diagnosis and what its report points to (DiagnosisContext
// holds pointers into it).
struct FrameDiagnosis {
  TripletData data;
  Image elevation;
  ElevationDiagnosis diagnosis, at_truth;
  DiagnosisContext context;
  SigmaCalibration calibration;
  ElevationSolution refined;
  PhotometricFit fit;         // the elevation's photometric self-check
  bool truth_pixels = false;  // a ground truth with a finite pixel
};

// The elevation to diagnose (refined with the motions, read from
// --solution, or solved now) and the options of the cost it minimized.
bool FrameElevation(const ElevationSolverOptions& solver_options,
                    const std::string& name, FrameDiagnosis* f,
                    ElevationSolverOptions* solved_with, std::string* error) {
  if (!FLAGS_refine_motion) {
    return FrameSolution(solver_options, FLAGS_solution, name, f->data,
                         &f->elevation, solved_with, &f->fit, error);
  }
  *solved_with = solver_options;
  f->context.refined = &f->refined;
  return SolveWithMotion(solver_options, &f->data, &f->refined, &f->elevation,
                         &f->fit, error);
}

// Diagnoses the elevation at the solution and, with ground truth, at the
// truth (and calibrates σ against it); the verdict takes the photometric fit.
bool DiagnoseFrame(const DiagnosisOptions& options,
                   const ElevationSolverOptions& solved_with, FrameDiagnosis* f,
                   std::string* error) {
  // The elevation's diagnosis at the refined motions, held fixed.
  ElevationSolverOptions fixed_motion = solved_with;
  fixed_motion.refine_motion = false;
  const ElevationProblemData& problem = f->data.problem;
  const PhotometricFit& fit = f->fit;
  if (!DiagnoseElevation(OptionsForFit(options, fit), fixed_motion, problem,
                         f->elevation, &f->diagnosis, error)) {
    return false;
  }
  ApplyPhotometricFit(fit, f->elevation, problem.sonar->max_elevation_rad(),
                      &f->diagnosis);
  // A truth map without a finite pixel has nothing to diagnose at or to
  // calibrate against; like filter and label, it is accepted (issue 21,
  // case 11), and the calibration is said to be undefined.
  f->truth_pixels =
      f->data.has_truth && CountFinitePixels(f->data.truth_elevation_rad) > 0;
  if (f->truth_pixels) {
    DiagnosisOptions truth_options = options;
    truth_options.posterior = false;
    if (!DiagnoseElevation(truth_options, fixed_motion, problem,
                           f->data.truth_elevation_rad, &f->at_truth, error)) {
      return false;
    }
    f->context.at_truth = &f->at_truth;
    if (options.posterior) {
      f->calibration = CalibrateSigma(f->elevation, f->data.truth_elevation_rad,
                                      f->diagnosis.sigma_rad);
      f->context.calibration = &f->calibration;
    }
  }
  f->context.motions = AnalyzeSourceMotions(problem);
  return true;
}

// The frame's one-line summary on stdout.
void PrintFrame(const std::string& name, const FrameDiagnosis& f) {
  const ElevationDiagnosis& d = f.diagnosis;
  std::cout << name << ": " << ToString(d.verdict) << ", observable fraction "
            << d.observable_fraction << " (sigma_data < "
            << d.sigma_threshold_rad << " rad), effective rank "
            << d.effective_rank << " of " << d.num_solved_pixels
            << ", median sigma " << d.median_sigma_rad << " rad";
  if (f.context.calibration != nullptr) {
    std::cout << "; error within 2 sigma for "
              << 100.0 * f.calibration.within_2_sigma << "% of "
              << f.calibration.num_pixels << " pixels, rms of error/sigma "
              << f.calibration.rms_z;
  } else if (f.data.has_truth && !f.truth_pixels) {
    std::cout << "; calibration undefined: the ground truth has no finite "
                 "pixel";
  }
  if (f.context.refined != nullptr) {
    PrintFixedComponents(f.refined);
    std::cout << "; the motions' uncertainty implies an elevation error of "
              << f.refined.motion_elevation_error.mean_abs_error_rad << " rad";
  }
  std::cout << "; " << d.total_seconds << " s" << std::endl;
  if (f.context.refined != nullptr) {
    WarnIfNavigationLimits(name, f.refined, d.median_sigma_rad);
  }
}

}  // namespace

int RunDiagnose(int /*argc*/, char** /*argv*/) {
  DiagnosisOptions options;
  ElevationSolverOptions solver_options;
  std::string error;
  if (!RequireFlags({"dataset", "output"}, &error) ||
      !DiagnosisOptionsFromFlags(&options, &error) ||
      !DiagnoseSolverOptionsFromFlags(&solver_options, &error)) {
    return ReportError(kName, error);
  }
  if (FLAGS_refine_motion && !FLAGS_solution.empty()) {
    return ReportError(kName,
                       "--refine_motion solves each triplet now; it cannot "
                       "take --solution");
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
    FrameDiagnosis f;
    ElevationSolverOptions solved_with;
    if (!LoadTripletData(sequence, triplet, sonar, &f.data, &error) ||
        !FrameElevation(solver_options, triplet.target, &f, &solved_with,
                        &error) ||
        !DiagnoseFrame(options, solved_with, &f, &error) ||
        !WriteDiagnosisOutputs(FLAGS_output, triplet.target, sonar, options,
                               f.diagnosis, f.context, &error)) {
      ReportFrameError(kName, triplet.target, error);
      ++failures;
      continue;
    }
    PrintFrame(triplet.target, f);
  }
  return FramesExitCode(failures);
}

}  // namespace fls3d
