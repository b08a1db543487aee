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

#include <cmath>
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
  // The vertical beam-pattern term (BeamPattern below), estimated per frame
  // with the gain fields; on by default (robustness matrix before/after in
  // docs/photometric_model.md), off = the gain fields alone.
  bool beam_pattern = true;
  // τ of the zero-mean Gaussian prior on each beam coefficient (c1, c2,
  // dimensionless: φ in units of the half aperture), > 0.
  double beam_prior_sd = 4.0;
  // The nested-model test: the beam is kept only where it explains at least
  // this share of the residual variance the gain fields leave, in [0, 1).
  // Fine-level fits under speckle alone explain 0.01-1.7% (and their small
  // beam costs t_z accuracy), every beam or bgs fit there 8.8% or more.
  double beam_min_explained_share = 0.05;
  // The beam fit's instruments: with σ > 0 [px] the beam is estimated by
  // instrumental variables, the regressors instrumented by the same
  // computed from the elevations smoothed over the target grid by a
  // normalized Gaussian of σ per source (0 = least squares on the
  // regressors as they are). The map's pixel errors are errors in the
  // regressors, and the solve chose them to explain those very pixels'
  // speckle, so a least-squares beam comes out too weak, and a too weak
  // beam is made up for by a too large elevation scale (t_z with beam and
  // speckle). The smoothed elevations average those errors out; as
  // instruments, not regressors, they do not bias the beam where the
  // smoothing removes true structure. Where the instruments are weak
  // (correlation below 0.5 with a regressor), least squares. In [0, 64].
  double beam_regressor_smoothing_px = 8.0;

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
  // The 4 nodes around (row, col) and their bilinear weights.
  void Weights(double row, double col, int node[4], double weight[4]) const;

 private:
  GainFieldOptions options_;
  int rows_, cols_;
  std::vector<double> gain_;  // range_nodes x azimuth_nodes, row-major
};

// The vertical beam pattern: a seabed point's echo is scaled by the beam's
// response b(φ) at its elevation in the view, so the target sees a source's
// intensity times b(φ_t) / b(φ_s), φ_s the point's elevation in the source
// (the warp computes it). log b(φ) = c1 u + c2 u², u = φ / h, h the half
// aperture: a low-order beam shape (c2 < 0 a main lobe centred on the
// axis, c1 its tilt). Unlike a gain field over range and azimuth it varies
// with elevation, as the change of a point's brightness between views does.
struct BeamPattern {
  double c1 = 0.0, c2 = 0.0;
  double half_aperture_rad = 1.0;

  bool identity() const { return c1 == 0.0 && c2 == 0.0; }
  // b(φ_t) / b(φ_s); T a double or a ceres::Jet.
  template <typename T>
  T Ratio(const T& target_elevation_rad, const T& source_elevation_rad) const {
    using std::exp;
    const T ut = target_elevation_rad / half_aperture_rad;
    const T us = source_elevation_rad / half_aperture_rad;
    return exp(c1 * (ut - us) + c2 * (ut * ut - us * us));
  }
};

// One target pixel (row, col) seen from source `source`: the target
// intensity y, the raw warped source intensity x, and the point's elevation
// in the target and the source [rad].
struct BeamSample {
  int source;
  float row, col;
  float target, warped;
  float target_elevation_rad, source_elevation_rad;
};

// The beam pattern that best explains log y - log x = c1 Δu + c2 Δ(u²) +
// log g_s(row, col) jointly with each source's log gain field (bilinear
// over the same nodes as GainField, an image of rows x cols), so that the
// beam takes only what a smooth gain over range and azimuth cannot
// explain; least squares with the prior N(0, τ²) on c1 and c2 and the gain
// fields' own prior (worth prior_samples samples per node towards log g =
// 0), the residual scale taken robustly (1.4826 MAD). Samples below
// min_intensity are left out, and after each pass those beyond
// outlier_scales robust scales. log b is held concave, c2 <= 0: a main
// lobe, as is the seabed's backscatter against grazing angle (Lambert's
// sin² of it); an anti-lobe (c2 > 0) is how the fit takes a plane's range
// gain for a beam, and its φ-derivative then bends the map. The identity
// unless the beam explains at least beam_min_explained_share of the
// residual variance left by the gain fields alone (c'S c / (σ² n), S the
// information on c with the gains profiled out). The gains found here are
// discarded: the caller refits the fields (GainField::Fit) on the
// beam-corrected x. With options.beam_regressor_smoothing_px > 0 the
// estimate is by instrumental variables: Δu and Δ(u²) instrumented by the
// same computed from the samples' elevations smoothed over the rows x
// cols grid, per source (a sample's row and col round to its pixel).
// The instruments' smoothings run on at most `num_threads` threads (the
// result does not depend on them).
BeamPattern FitBeamPattern(const GainFieldOptions& options,
                           double half_aperture_rad, int rows, int cols,
                           int num_sources,
                           const std::vector<BeamSample>& samples,
                           int num_threads = 1);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_GAIN_FIELD_H_
