#include "eval/frame_metrics.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "eval/point_cloud.h"
#include "util/check_error.h"
#include "util/statistics.h"

namespace fls3d {
namespace {

std::string SizeOf(const Image& image) {
  return std::to_string(image.rows()) + "x" + std::to_string(image.cols());
}

}  // namespace

std::string ThresholdLabel(double threshold_m) {
  std::ostringstream s;
  s << threshold_m * 1000.0 << "mm";
  return s.str();
}

const char* CloudTruthName(CloudTruth truth) {
  return truth == CloudTruth::kSurface ? "surface" : "grid";
}

bool EvalOptions::Check(std::string* error) const {
  std::string why;
  if (!cloud.Check(&why)) {
    if (error != nullptr) *error = "cloud." + why;
    return false;
  }
  if (!(surface_spacing_m > 0.0 && surface_spacing_m <= 0.001)) {
    return check::Fail(error,
                       "surface_spacing_m = " + check::Num(surface_spacing_m) +
                           " must be in (0, 0.001]");
  }
  if (max_surface_samples < 1) {
    return check::Fail(
        error, "max_surface_samples = " + check::Num(max_surface_samples) +
                   " must be >= 1");
  }
  return true;
}

bool EvaluateFrame(const SonarModel& sonar, const std::string& frame,
                   const Image& predicted_rad, const Image& truth_rad,
                   const EvalOptions& options, FrameMetrics* metrics,
                   std::string* error) {
  return EvaluateFrame(sonar, frame, predicted_rad, truth_rad, nullptr, options,
                       metrics, error);
}

bool EvaluateFrame(const SonarModel& sonar, const std::string& frame,
                   const Image& predicted_rad, const Image& truth_rad,
                   const SurfacePolylines* surface, const EvalOptions& options,
                   FrameMetrics* metrics, std::string* error) {
  const std::string expected =
      std::to_string(sonar.rows()) + "x" + std::to_string(sonar.cols());
  for (const auto& [what, image] :
       {std::pair<const char*, const Image*>{"predicted", &predicted_rad},
        {"truth", &truth_rad}}) {
    if (image->rows() != sonar.rows() || image->cols() != sonar.cols()) {
      *error = "frame " + frame + ": " + what + " elevation map is " +
               SizeOf(*image) + ", the sonar's image is " + expected;
      return false;
    }
  }
  PointCloud truth_cloud;
  if (surface != nullptr) {
    const double samples =
        SurfaceSampleCount(*surface, options.surface_spacing_m);
    if (samples > options.max_surface_samples) {
      *error = "frame " + frame + ": its ground-truth surface would give " +
               check::Num(samples) + " samples every " +
               check::Num(options.surface_spacing_m) + " m, more than " +
               check::Num(options.max_surface_samples);
      return false;
    }
    truth_cloud = SampleSurfacePolylines(*surface, options.surface_spacing_m);
  } else {
    truth_cloud = PointCloudFromElevation(sonar, truth_rad);
  }
  metrics->frame = frame;
  metrics->cloud_truth =
      surface != nullptr ? CloudTruth::kSurface : CloudTruth::kGrid;
  metrics->elevation = CompareElevation(predicted_rad, truth_rad);
  metrics->cloud = CompareClouds(PointCloudFromElevation(sonar, predicted_rad),
                                 truth_cloud, options.cloud);
  return true;
}

std::vector<std::pair<std::string, double>> MetricValues(
    const FrameMetrics& m) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool compared = m.elevation.num_pixels > 0;
  std::vector<std::pair<std::string, double>> values = {
      {"num_truth_pixels", m.elevation.num_truth_pixels},
      {"num_compared_pixels", m.elevation.num_pixels},
      {"coverage",
       m.elevation.num_truth_pixels > 0 ? m.elevation.coverage() : nan},
      {"mae_rad", compared ? m.elevation.mae_rad : nan},
      {"median_abs_error_rad",
       compared ? m.elevation.median_abs_error_rad : nan},
      {"num_predicted_points", m.cloud.num_predicted_points},
      {"num_truth_points", m.cloud.num_truth_points},
      {"accuracy_m2", m.cloud.accuracy_m2},
      {"completeness_m2", m.cloud.completeness_m2},
      {"chamfer", m.cloud.chamfer},
  };
  for (const FScore& f : m.cloud.fscores) {
    const std::string tau = ThresholdLabel(f.threshold_m);
    values.push_back({"precision_" + tau, f.precision});
    values.push_back({"recall_" + tau, f.recall});
    values.push_back({"fscore_" + tau, f.fscore});
  }
  return values;
}

std::vector<MetricAggregate> AggregateMetrics(
    const std::vector<FrameMetrics>& frames) {
  std::vector<MetricAggregate> out;
  if (frames.empty()) return out;
  std::vector<std::vector<std::pair<std::string, double>>> table;
  for (const FrameMetrics& f : frames) table.push_back(MetricValues(f));
  for (size_t k = 0; k < table[0].size(); ++k) {
    MetricAggregate a;
    a.name = table[0][k].first;
    std::vector<double> finite;
    for (const auto& row : table) {
      if (std::isfinite(row[k].second)) finite.push_back(row[k].second);
    }
    a.count = static_cast<int>(finite.size());
    double sum = 0.0;
    for (double v : finite) sum += v;
    a.mean = finite.empty() ? std::numeric_limits<double>::quiet_NaN()
                            : sum / finite.size();
    a.median = Median(&finite);
    out.push_back(a);
  }
  return out;
}

}  // namespace fls3d
