// Every metric of the paper's Table II for one predicted elevation map
// against its ground truth, and their aggregation over frames:
//   MAE (Eq. 18, radians; elevation_error.h), chamfer distance (Eq. 19) and
//   f-scores (cloud_metrics.h) between the point clouds of Eq. 3
//   (point_cloud.h). The predicted cloud holds every pixel with a finite
//   prediction. The ground-truth cloud is, when the frame has one, the dense
//   surface of surface_polylines.h sampled every surface_spacing_m (the
//   paper's "entire sensible region"), else every pixel with a finite truth
//   (the "grid" ground truth: a grid point lies about one beam width from
//   its azimuth neighbours, so its chamfer distance and f-score are not
//   comparable with the paper's Table II).
#ifndef FLS3D_EVAL_FRAME_METRICS_H_
#define FLS3D_EVAL_FRAME_METRICS_H_

#include <string>
#include <utility>
#include <vector>

#include "eval/cloud_metrics.h"
#include "eval/elevation_error.h"
#include "eval/surface_polylines.h"
#include "solver/image.h"
#include "solver/sonar_model.h"

namespace fls3d {

struct EvalOptions {
  CloudMetricsOptions cloud;
  // Spacing of the samples on a dense ground-truth surface [m], in
  // (0, 1 mm]: a sample is at most half of it from the curve, well below
  // the 1 mm f-score threshold.
  double surface_spacing_m = 0.0002;
  // The most samples one surface may give (bounds the allocation a
  // surface/NAME.ply drives); more is an error naming the frame.
  int max_surface_samples = 50000000;

  bool Check(std::string* error) const;  // names the field: "cloud.<field>"
};

// Which ground-truth cloud the point-cloud metrics used.
enum class CloudTruth { kGrid, kSurface };
// "grid" or "surface", as eval's outputs name it.
const char* CloudTruthName(CloudTruth truth);

struct FrameMetrics {
  std::string frame;  // the target frame's name
  CloudTruth cloud_truth = CloudTruth::kGrid;
  ElevationErrorStats elevation;
  CloudComparison cloud;
};

// False, naming the map, when predicted or truth is not
// sonar.rows() x sonar.cols(), or when `surface` would give more than
// options.max_surface_samples samples. `surface` (may be null: the grid
// ground truth) is the frame's dense ground truth in the sonar frame.
// Requires options.Check().
bool EvaluateFrame(const SonarModel& sonar, const std::string& frame,
                   const Image& predicted_rad, const Image& truth_rad,
                   const SurfacePolylines* surface, const EvalOptions& options,
                   FrameMetrics* metrics, std::string* error);
// The grid ground truth only.
bool EvaluateFrame(const SonarModel& sonar, const std::string& frame,
                   const Image& predicted_rad, const Image& truth_rad,
                   const EvalOptions& options, FrameMetrics* metrics,
                   std::string* error);

// The metrics as named numbers, in a fixed order (the columns of the CSV
// and Markdown outputs): counts, then MAE, then cloud metrics. f-score
// names carry the threshold in millimetres, e.g. "fscore_1mm".
std::vector<std::pair<std::string, double>> MetricValues(
    const FrameMetrics& metrics);

// A threshold as the metric names print it: 0.001 -> "1mm", 5e-4 -> "0.5mm".
std::string ThresholdLabel(double threshold_m);

// One metric over frames: mean and median of its finite values, and how
// many frames had one (a metric is NaN where it is undefined, e.g. the
// chamfer distance of an empty prediction).
struct MetricAggregate {
  std::string name;
  double mean = 0.0;    // NaN when count = 0
  double median = 0.0;  // NaN when count = 0
  int count = 0;
};

// Per metric of MetricValues, same order; empty when `frames` is.
std::vector<MetricAggregate> AggregateMetrics(
    const std::vector<FrameMetrics>& frames);

}  // namespace fls3d

#endif  // FLS3D_EVAL_FRAME_METRICS_H_
