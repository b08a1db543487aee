// fls3d eval: the paper's Table II metrics (MAE, chamfer distance, f-score
// at 1 and 3 mm) of predicted elevation maps against a sequence's ground
// truth, per frame and aggregated (eval/frame_metrics.h). The clouds are
// compared with the dense surface/NAME.ply when the sequence has one for
// every evaluated frame, with the ground-truth map's pixel grid when it has
// none; a mix would average incomparable numbers, so it is an error.
#include <gflags/gflags.h>

#include <cmath>
#include <iostream>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "eval/frame_metrics.h"
#include "io/atomic_file.h"
#include "io/elevation_map.h"
#include "io/sequence.h"
#include "writers/eval_outputs.h"

DEFINE_string(predictions, "",
              "Folder of predicted NAME.elevation.npy maps (fls3d solve "
              "--output), one per target frame evaluated.");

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

}  // namespace

int RunEval(int /*argc*/, char** /*argv*/) {
  if (FLAGS_dataset.empty()) return ReportError(kName, "--dataset is required");
  if (FLAGS_predictions.empty())
    return ReportError(kName, "--predictions is required");
  if (FLAGS_output.empty()) return ReportError(kName, "--output is required");
  const EvalOptions options;
  std::string error;
  Sequence sequence;
  std::vector<Triplet> triplets;
  if (!LoadSequence(FLAGS_dataset, &sequence, &error) ||
      !SelectTriplets(sequence, FLAGS_frame, &triplets, &error)) {
    return ReportError(kName, error);
  }
  const SonarModel sonar(sequence.sonar);
  // Read and evaluate everything before writing anything.
  std::vector<FrameMetrics> frames;
  for (const Triplet& triplet : triplets) {
    Image truth, predicted;
    SurfacePolylines surface;
    bool present = false, has_surface = false;
    if (!LoadGroundTruthElevation(sequence, triplet.target, &truth, &present,
                                  &error) ||
        !LoadGroundTruthSurface(sequence, triplet.target, &surface,
                                &has_surface, &error)) {
      return ReportError(kName, error);
    }
    if (!present) {
      return ReportError(kName, sequence.ElevationPath(triplet.target) +
                                    ": missing (eval needs ground truth)");
    }
    if (!frames.empty() &&
        (frames[0].cloud_truth == CloudTruth::kSurface) != has_surface) {
      return ReportError(
          kName, sequence.SurfacePath(triplet.target) +
                     (has_surface ? ": exists but " : ": missing but ") +
                     sequence.SurfacePath(frames[0].frame) +
                     (has_surface ? " does not" : " exists") +
                     " (evaluate frames of one kind of ground truth together)");
    }
    FrameMetrics metrics;
    if (!LoadPrediction(sequence, triplet.target, &predicted, &error) ||
        !EvaluateFrame(sonar, triplet.target, predicted, truth,
                       has_surface ? &surface : nullptr, options, &metrics,
                       &error)) {
      return ReportError(kName, error);
    }
    frames.push_back(metrics);
  }
  if (!MakeDirectories(FLAGS_output, &error) ||
      !WriteEvalOutputs(FLAGS_output, {FLAGS_dataset, FLAGS_predictions},
                        options, frames, &error)) {
    return ReportError(kName, error);
  }
  std::cout << EvalMarkdown(frames, AggregateMetrics(frames)) << std::flush;
  return 0;
}

}  // namespace fls3d
