// The photometric model of the solver (issue 14): a smooth multiplicative
// gain field per source, Ĩ'_s(p) = g_s(p) Ĩ_s(p), that explains the
// brightness changes between views the imaging model does not know (the
// vertical beam pattern seen at another elevation, heave changing grazing
// angle and range, receiver gain and TVG changes between pings). g is
// bilinear over a coarse grid of nodes in target range (rows) and azimuth
// (columns), so it cannot imitate the texture that carries the elevation.
//
// Fit (alternated with the elevation refinement, elevation_solver.cc): per
// node, a ratio of bilinearly weighted sums Σ w y / Σ w x of target
// intensities y and warped source intensities x: the sonar's brightness
// change is multiplicative, and a ratio of sums is not shrunk by
// misregistration as a least-squares slope is (regression dilution).
// Robust: samples where either intensity is below `min_intensity` (a pixel
// warped outside the source's signal, or a shadow) and, after the first
// pass, samples whose residual exceeds `outlier_scales` robust scales
// (1.4826 MAD) are left out. A weak prior towards 1 in log gain, worth
// `prior_samples` samples per node, keeps nodes with little signal near the
// identity: log g = N / (N + N0) · log(Σ w y / Σ w x).
#ifndef FLS3D_SOLVER_GAIN_FIELD_H_
#define FLS3D_SOLVER_GAIN_FIELD_H_

#include <string>
#include <vector>

namespace fls3d {

struct GainFieldOptions {
  int range_nodes = 4;          // >= 1 nodes along the rows
  int azimuth_nodes = 3;        // >= 1 nodes along the columns
  double prior_samples = 200;   // N0 >= 0, the prior's weight per node
  double min_intensity = 0.02;  // [intensity] >= 0
  double outlier_scales = 3.0;  // > 0
  int robust_passes = 3;        // >= 1 fits, each with the last's outliers

  bool Check(std::string* error) const;
};

// One target pixel seen from the source: its position, the target
// intensity y and the warped source intensity x (before any gain).
struct GainSample {
  float row, col;
  float target, warped;
};

class GainField {
 public:
  // The identity field of an image of rows x cols pixels.
  GainField(const GainFieldOptions& options, int rows, int cols);

  // Fits the field to `samples` (replacing the current one).
  void Fit(const std::vector<GainSample>& samples);
  // g at pixel (row, col).
  double Gain(double row, double col) const;
  const std::vector<double>& node_gains() const { return gain_; }

 private:
  // The 4 nodes around (row, col) and their bilinear weights.
  void Weights(double row, double col, int node[4], double weight[4]) const;

  GainFieldOptions options_;
  int rows_, cols_;
  std::vector<double> gain_;  // range_nodes x azimuth_nodes, row-major
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_GAIN_FIELD_H_
