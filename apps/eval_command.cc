// fls3d eval: the paper's Table II metrics (MAE, chamfer distance, f-score
// at 1 and 3 mm) of predicted elevation maps against a sequence's ground
// truth, per frame and aggregated (eval/frame_metrics.h). The clouds are
// compared with the dense surface/NAME.ply when the sequence has one for
// every evaluated frame, with the ground-truth map's pixel grid when it has
// none; a mix would average incomparable numbers, so it is an error.
#include <gflags/gflags.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "apps/command.h"
#include "apps/flag_options.h"
#include "apps/flags.h"
#include "eval/frame_metrics.h"
#include "io/atomic_file.h"
#include "io/elevation_map.h"
#include "io/sequence.h"
#include "writers/eval_outputs.h"

namespace fls3d {
namespace {

constexpr char kName[] = "eval";

// PRED/NAME.elevation.npy: the sonar's size, values under the rule of
// io/elevation_map.h (NaN = no estimate, else within the aperture).
bool LoadPrediction(const Sequence& sequence, const std::string& name,
                    Image* predicted, std::string* error) {
  return ReadElevationMap(JoinPath(FLAGS_predictions, name + ".elevation.npy"),
                          sequence.sonar, predicted, error);
}

bool FileExists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

// Whether every selected frame has a surface/NAME.ply (then the clouds are
// compared with the surfaces) or none has (with the truth's pixel grid); a
// mix is an error of the selection, not of a frame.
bool SurfaceKind(const Sequence& sequence, const std::vector<Triplet>& triplets,
                 bool* surfaces, std::string* error) {
  const std::string first = sequence.SurfacePath(triplets.front().target);
  *surfaces = FileExists(first);
  for (const Triplet& triplet : triplets) {
    const std::string path = sequence.SurfacePath(triplet.target);
    if (FileExists(path) == *surfaces) continue;
    *error = path + (*surfaces ? ": missing but " : ": exists but ") + first +
             (*surfaces ? " exists" : " does not") +
             " (evaluate frames of one kind of ground truth together)";
    return false;
  }
  return true;
}

// One frame's metrics: its ground truth (and surface) against its
// prediction.
bool EvaluateTriplet(const Sequence& sequence, const SonarModel& sonar,
                     const Triplet& triplet, const EvalOptions& options,
                     FrameMetrics* metrics, std::string* error) {
  Image truth, predicted;
  SurfacePolylines surface;
  bool present = false, has_surface = false;
  if (!LoadGroundTruthElevation(sequence, triplet.target, &truth, &present,
                                error) ||
      !LoadGroundTruthSurface(sequence, triplet.target, &surface, &has_surface,
                              error)) {
    return false;
  }
  if (!present) {
    *error = sequence.ElevationPath(triplet.target) +
             ": missing (eval needs ground truth)";
    return false;
  }
  return LoadPrediction(sequence, triplet.target, &predicted, error) &&
         EvaluateFrame(sonar, triplet.target, predicted, truth,
                       has_surface ? &surface : nullptr, options, metrics,
                       error);
}

}  // namespace

int RunEval(int /*argc*/, char** /*argv*/) {
  std::string error;
  if (!RequireFlags({"dataset", "predictions", "output"}, &error)) {
    return ReportError(kName, error);
  }
  const EvalOptions options;
  Sequence sequence;
  std::vector<Triplet> triplets;
  bool surfaces = false;
  if (!LoadSequence(FLAGS_dataset, &sequence, &error) ||
      !SelectTriplets(sequence, FLAGS_frame, &triplets, &error) ||
      !SurfaceKind(sequence, triplets, &surfaces, &error)) {
    return ReportError(kName, error);
  }
  const SonarModel sonar(sequence.sonar);
  // Every frame is evaluated before anything is written; the tables are
  // written only when all of them were (an aggregate over fewer frames than
  // asked for would read as the whole selection's).
  std::vector<FrameMetrics> frames;
  int failures = 0;
  for (const Triplet& triplet : triplets) {
    FrameMetrics metrics;
    if (!EvaluateTriplet(sequence, sonar, triplet, options, &metrics, &error)) {
      ReportFrameError(kName, triplet.target, error);
      ++failures;
      continue;
    }
    frames.push_back(metrics);
  }
  if (failures > 0) return FramesExitCode(failures);
  if (!MakeDirectories(FLAGS_output, &error) ||
      !WriteEvalOutputs(FLAGS_output, {FLAGS_dataset, FLAGS_predictions},
                        options, frames, &error)) {
    return ReportError(kName, error);
  }
  std::cout << EvalMarkdown(frames, AggregateMetrics(frames)) << std::flush;
  return 0;
}

}  // namespace fls3d
