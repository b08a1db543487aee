#include "eval/cloud_metrics.h"

#include <glog/logging.h>

#include <cmath>
#include <limits>
#include <nanoflann.hpp>

#include "util/check_error.h"

namespace fls3d {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// nanoflann's dataset interface over a PointCloud.
struct CloudAdaptor {
  const PointCloud* cloud;
  size_t kdtree_get_point_count() const { return cloud->size(); }
  double kdtree_get_pt(size_t index, size_t dim) const {
    return (*cloud)[index][static_cast<int>(dim)];
  }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox& /*box*/) const {
    return false;  // let nanoflann compute it
  }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>, CloudAdaptor, 3,
    size_t>;

// Mean of the squared distances and the share below each squared threshold.
void Summarize(const std::vector<double>& squared,
               const std::vector<double>& thresholds_m, double* mean,
               std::vector<double>* shares) {
  shares->assign(thresholds_m.size(), kNaN);
  if (squared.empty()) {
    *mean = kNaN;
    return;
  }
  double sum = 0.0;
  std::vector<size_t> below(thresholds_m.size(), 0);
  for (double d2 : squared) {
    sum += d2;
    for (size_t k = 0; k < thresholds_m.size(); ++k) {
      if (d2 < thresholds_m[k] * thresholds_m[k]) ++below[k];
    }
  }
  *mean = sum / squared.size();
  for (size_t k = 0; k < thresholds_m.size(); ++k) {
    (*shares)[k] = double(below[k]) / squared.size();
  }
}

}  // namespace

bool CloudMetricsOptions::Check(std::string* error) const {
  if (!(chamfer_scale > 0.0) || !std::isfinite(chamfer_scale)) {
    return check::Fail(error, "chamfer_scale = " + check::Num(chamfer_scale) +
                                  " must be finite and > 0");
  }
  for (size_t k = 0; k < fscore_thresholds_m.size(); ++k) {
    const double t = fscore_thresholds_m[k];
    if (!(t > 0.0) || !std::isfinite(t)) {
      return check::Fail(error, "fscore_thresholds_m[" + std::to_string(k) +
                                    "] = " + check::Num(t) +
                                    " must be finite and > 0");
    }
  }
  return true;
}

std::vector<double> NearestSquaredDistances(const PointCloud& reference,
                                            const PointCloud& queries) {
  std::vector<double> squared(queries.size(),
                              std::numeric_limits<double>::infinity());
  if (reference.empty()) return squared;
  const CloudAdaptor adaptor{&reference};
  const KdTree tree(3, adaptor,
                    nanoflann::KDTreeSingleIndexAdaptorParams(/*leaf=*/10));
  for (size_t q = 0; q < queries.size(); ++q) {
    size_t index = 0;
    double d2 = 0.0;
    const size_t found = tree.knnSearch(queries[q].data(), 1, &index, &d2);
    CHECK_EQ(found, 1u);
    squared[q] = d2;
  }
  return squared;
}

double HarmonicFScore(double precision, double recall) {
  if (precision == 0.0 || recall == 0.0) return 0.0;
  if (std::isnan(precision) || std::isnan(recall)) return kNaN;
  return 2.0 * precision * recall / (precision + recall);
}

CloudComparison CompareClouds(const PointCloud& predicted,
                              const PointCloud& truth,
                              const CloudMetricsOptions& options) {
  CloudComparison out;
  out.num_predicted_points = static_cast<int>(predicted.size());
  out.num_truth_points = static_cast<int>(truth.size());
  const std::vector<double>& tau = options.fscore_thresholds_m;
  std::vector<double> precision, recall;
  Summarize(NearestSquaredDistances(truth, predicted), tau, &out.accuracy_m2,
            &precision);
  Summarize(NearestSquaredDistances(predicted, truth), tau,
            &out.completeness_m2, &recall);
  // Against an empty cloud every distance is +inf: the shares are 0 (or NaN
  // over an empty set), the means have no value.
  if (truth.empty()) out.accuracy_m2 = kNaN;
  if (predicted.empty()) out.completeness_m2 = kNaN;
  out.chamfer_scale = options.chamfer_scale;
  out.chamfer = options.chamfer_scale * (out.accuracy_m2 + out.completeness_m2);
  for (size_t k = 0; k < tau.size(); ++k) {
    out.fscores.push_back({tau[k], precision[k], recall[k],
                           HarmonicFScore(precision[k], recall[k])});
  }
  return out;
}

}  // namespace fls3d
