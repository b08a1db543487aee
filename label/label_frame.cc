#include "label/label_frame.h"

#include <nlohmann/json.hpp>

#include "io/elevation_map.h"
#include "io/triplet_problem.h"
#include "label/label_fingerprint.h"
#include "label/label_outputs.h"
#include "solver/motion_field.h"
#include "solver/motion_observability.h"
#include "solver/photometric_fit.h"
#include "util/check_error.h"
#include "writers/diagnosis_outputs.h"
#include "writers/solve_outputs.h"

namespace fls3d {
namespace {

// The solve report (writers/solve_outputs.h) with the frame's label verdict.
std::string LabelReportJson(const LabelRecord& record,
                            const SolveSummary& summary,
                            const ElevationSolution& solution,
                            const ElevationErrorStats* truth,
                            const ElevationSolverOptions& options) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(
      SolveReportJson(record.frame, summary, solution, truth, &options));
  nlohmann::ordered_json label;
  label["status"] = LabelStatusName(record.status);
  label["num_training_pixels"] = record.num_training_pixels;
  label["observable_fraction"] =
      record.observable_fraction < 0.0
          ? nlohmann::ordered_json(nullptr)
          : nlohmann::ordered_json(record.observable_fraction);
  j["label"] = label;
  return j.dump(2) + "\n";
}

// What the frame ends as: an unusable solve, a motion that does not determine
// the elevation, images the photometric model does not explain (the σ the
// diagnosis then holds is the bounds' prior), or ok.
LabelStatus LabelStatusOf(const SolveSummary& summary,
                          const ElevationDiagnosis& diagnosis) {
  if (!summary.usable) return kLabelNotConverged;
  if (diagnosis.degenerate) return kLabelDegenerate;
  if (diagnosis.verdict == FrameVerdict::kUnexplained) {
    return kLabelUnexplained;
  }
  return kLabelOk;
}

// Training mask: solved ∧ confident ∧ converged, empty unless the frame's
// status is ok (a degenerate or unexplained frame, or an unusable solve,
// trains nothing).
Mask TrainingMask(const LabelFrameOptions& options, const SonarModel& sonar,
                  const ElevationSolution& solution,
                  const ElevationDiagnosis& diagnosis, LabelRecord* record) {
  Mask training(solution.solved.rows(), solution.solved.cols());
  if (record->status != kLabelOk) return training;
  const double max_sigma_rad =
      options.max_sigma_fraction * 2.0 * sonar.max_elevation_rad();
  for (size_t p = 0; p < training.size(); ++p) {
    training[p] =
        solution.solved[p] && diagnosis.sigma_rad.data()[p] < max_sigma_rad;
    record->num_training_pixels += training[p];
  }
  return training;
}

// Writes the frame's label files (elevation, σ, mask, reports) and, last,
// its completion record.
bool WriteLabels(const LabelFrameOptions& options,
                 const ElevationSolverOptions& solver_options,
                 const std::string& output, const TripletData& data,
                 const ElevationSolution& solution, const SolveSummary& summary,
                 const ElevationDiagnosis& diagnosis, const Mask& training,
                 LabelRecord* record, std::string* error) {
  ElevationErrorStats stats;
  DiagnosisContext diagnosis_context;
  SigmaCalibration calibration;
  if (data.has_truth) {
    stats = CompareElevation(solution.elevation_rad, data.truth_elevation_rad);
  }
  // As fls3d diagnose: a truth without a finite pixel has no calibration
  // (an all-zero one read as "0% within 2 sigma").
  if (data.has_truth && CountFinitePixels(data.truth_elevation_rad) > 0) {
    calibration = CalibrateSigma(solution.elevation_rad,
                                 data.truth_elevation_rad, diagnosis.sigma_rad);
    diagnosis_context.calibration = &calibration;
  }
  diagnosis_context.motions = AnalyzeSourceMotions(data.problem);
  FrameLabelFiles files;
  files.elevation_rad = &solution.elevation_rad;
  files.sigma_rad = &diagnosis.sigma_rad;
  files.training_mask = &training;
  files.report_json =
      LabelReportJson(*record, summary, solution,
                      data.has_truth ? &stats : nullptr, solver_options);
  files.diagnosis_json = DiagnosisJson(record->frame, options.diagnosis,
                                       diagnosis, diagnosis_context);
  return WriteFrameLabels(output, record->frame, files, record, error) &&
         WriteCompletionRecord(output, *record, error);
}

}  // namespace

bool LabelFrameOptions::Check(std::string* error) const {
  std::string why;
  if (!solver.Check(&why)) return check::Fail(error, "solver." + why);
  if (!diagnosis.Check(&why)) return check::Fail(error, "diagnosis." + why);
  if (!diagnosis.posterior) {
    return check::Fail(error,
                       "diagnosis.posterior = false: the labels need the "
                       "posterior sigma");
  }
  if (!(max_sigma_fraction > 0.0 && max_sigma_fraction <= 1.0)) {
    return check::Fail(
        error, "max_sigma_fraction = " + check::Num(max_sigma_fraction) +
                   " must be in (0, 1]");
  }
  return true;
}

void LabelFrame(const LabelFrameOptions& options, const Sequence& sequence,
                const SonarModel& sonar, int index, const Triplet& triplet,
                ceres::Context* context, const std::string& output,
                LabelRecord* record) {
  *record = LabelRecord();
  record->index = index;
  record->frame = triplet.target;
  record->image = PathRelativeTo(sequence.ImagePath(triplet.target), output);
  auto fail = [&](const std::string& error) {
    LabelRecord failed;
    failed.inputs = record->inputs;
    failed.index = index;
    failed.frame = triplet.target;
    failed.status = kLabelFailed;
    failed.image = record->image;
    failed.error = error;
    *record = failed;
    std::string ignored;  // a frame whose record cannot be written is redone
    WriteCompletionRecord(output, *record, &ignored);
  };

  ElevationSolverOptions solver_options = options.solver;
  solver_options.num_threads = 1;
  solver_options.context = context;
  TripletData data;
  ElevationSolution solution;
  SolveSummary summary;
  std::string error;
  if (!LabelFingerprint(options, sequence, triplet, &record->inputs, &error)) {
    return fail(error);
  }
  if (!LoadTripletData(sequence, triplet, sonar, &data, &error) ||
      !SolveElevation(solver_options, data.problem, &solution, &summary,
                      &error)) {
    return fail(error);
  }
  record->final_cost = summary.final_cost;
  // With refine_motion the labels belong to the refined motions: the
  // diagnosis holds them fixed, as `fls3d diagnose --refine_motion` does
  // (it linearized at the navigation's before, with other σ).
  UseRefinedMotions(solution, &data.problem);
  ElevationSolverOptions diagnosed_with = solver_options;
  diagnosed_with.refine_motion = false;
  ElevationDiagnosis diagnosis;
  if (!DiagnoseElevation(OptionsForFit(options.diagnosis, summary.fit),
                         diagnosed_with, data.problem, solution.elevation_rad,
                         &diagnosis, &error)) {
    return fail("diagnosis: " + error);
  }
  record->observable_fraction = diagnosis.observable_fraction;
  // A frame the photometric model does not explain has no confident pixel.
  ApplyPhotometricFit(summary.fit, solution.elevation_rad,
                      sonar.max_elevation_rad(), &diagnosis);

  record->status = LabelStatusOf(summary, diagnosis);
  const Mask training =
      TrainingMask(options, sonar, solution, diagnosis, record);
  if (!WriteLabels(options, solver_options, output, data, solution, summary,
                   diagnosis, training, record, &error)) {
    return fail(error);
  }
}

}  // namespace fls3d
