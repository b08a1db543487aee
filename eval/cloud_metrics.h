// Point-cloud metrics of the paper's Table II between a predicted cloud S1
// and a ground-truth cloud S2 (metres):
//   chamfer distance (Eq. 19), with the scale ν:
//     CD = ν/|S1| Σ_{x∈S1} min_{y∈S2} |x - y|² + ν/|S2| Σ_{y∈S2} min_{x∈S1} |x
//     - y|²
//   f-score at a threshold τ (Knapitsch et al. 2017, Tanks and Temples):
//     precision P = share of S1 points closer than τ to S2,
//     recall    R = share of S2 points closer than τ to S1,
//     F = 2 P R / (P + R).
// Nearest neighbours come from a k-d tree (nanoflann), exact, not brute force.
//
// Empty clouds: a share over an empty set is undefined (NaN), so with an
// empty prediction P = NaN and R = 0, with an empty truth P = 0 and R = NaN;
// F is 0 whenever P or R is 0 (the harmonic mean's limit), NaN when both are
// undefined. CD is NaN when either cloud is empty (a nearest neighbour does
// not exist).
#ifndef FLS3D_EVAL_CLOUD_METRICS_H_
#define FLS3D_EVAL_CLOUD_METRICS_H_

#include <string>
#include <vector>

#include "eval/point_cloud.h"

namespace fls3d {

struct CloudMetricsOptions {
  double chamfer_scale = 500.0;  // ν of Eq. 19 (paper: 500), > 0
  // f-score thresholds τ [m] (paper: 1 mm and 3 mm), each > 0.
  std::vector<double> fscore_thresholds_m = {0.001, 0.003};

  bool Check(std::string* error) const;
};

struct FScore {
  double threshold_m = 0.0;
  double precision = 0.0;  // [0, 1] or NaN
  double recall = 0.0;     // [0, 1] or NaN
  double fscore = 0.0;     // [0, 1] or NaN
};

struct CloudComparison {
  int num_predicted_points = 0;  // |S1|
  int num_truth_points = 0;      // |S2|
  // Mean squared nearest-neighbour distance S1 -> S2 (accuracy) and
  // S2 -> S1 (completeness) [m²]; NaN when either cloud is empty.
  double accuracy_m2 = 0.0;
  double completeness_m2 = 0.0;
  double chamfer_scale = 0.0;   // the ν used
  double chamfer = 0.0;         // Eq. 19: ν (accuracy + completeness) [m²]
  std::vector<FScore> fscores;  // one per options threshold, same order
};

// The squared distance from each query point to its nearest point of
// `reference` [m²]; +inf for every query when `reference` is empty.
std::vector<double> NearestSquaredDistances(const PointCloud& reference,
                                            const PointCloud& queries);

// The harmonic mean of the empty-cloud rules above.
double HarmonicFScore(double precision, double recall);

// Requires options.Check().
CloudComparison CompareClouds(const PointCloud& predicted,
                              const PointCloud& truth,
                              const CloudMetricsOptions& options);

}  // namespace fls3d

#endif  // FLS3D_EVAL_CLOUD_METRICS_H_
