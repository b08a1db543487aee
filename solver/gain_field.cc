#include "solver/gain_field.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "solver/image.h"
#include "solver/speckle_filter.h"
#include "util/check_error.h"
#include "util/statistics.h"
#include "util/thread_pool.h"

namespace fls3d {

using check::Fail;
using check::Num;

bool GainFieldOptions::Check(std::string* error) const {
  if (range_nodes < 1 || range_nodes > 64) {
    return Fail(error, "range_nodes = " + std::to_string(range_nodes) +
                           " must be in [1, 64]");
  }
  if (azimuth_nodes < 1 || azimuth_nodes > 64) {
    return Fail(error, "azimuth_nodes = " + std::to_string(azimuth_nodes) +
                           " must be in [1, 64]");
  }
  if (!(prior_samples >= 0.0) || !std::isfinite(prior_samples)) {
    return Fail(error,
                "prior_samples = " + Num(prior_samples) + " must be >= 0");
  }
  if (!(min_intensity >= 0.0 && min_intensity < 1.0)) {
    return Fail(error,
                "min_intensity = " + Num(min_intensity) + " must be in [0, 1)");
  }
  if (!(outlier_scales > 0.0) || !std::isfinite(outlier_scales)) {
    return Fail(error,
                "outlier_scales = " + Num(outlier_scales) + " must be > 0");
  }
  if (!(beam_prior_sd > 0.0) || !std::isfinite(beam_prior_sd)) {
    return Fail(error,
                "beam_prior_sd = " + Num(beam_prior_sd) + " must be > 0");
  }
  if (!(beam_min_explained_share >= 0.0 && beam_min_explained_share < 1.0)) {
    return Fail(error,
                "beam_min_explained_share = " + Num(beam_min_explained_share) +
                    " must be in [0, 1)");
  }
  if (!(beam_regressor_smoothing_px >= 0.0 &&
        beam_regressor_smoothing_px <= 64.0)) {
    return Fail(error, "beam_regressor_smoothing_px = " +
                           Num(beam_regressor_smoothing_px) +
                           " must be in [0, 64]");
  }
  if (robust_passes < 1) {
    return Fail(error, "robust_passes = " + std::to_string(robust_passes) +
                           " must be >= 1");
  }
  return true;
}

GainField::GainField(const GainFieldOptions& options, int rows, int cols)
    : options_(options),
      rows_(rows),
      cols_(cols),
      gain_(static_cast<size_t>(options.range_nodes) * options.azimuth_nodes,
            1.0) {}

namespace {

// Node interval of coordinate x in [0, size - 1] over `nodes` evenly spaced
// nodes: the lower node and the weight of the upper one.
void Interval(double x, int size, int nodes, int* lower, double* t) {
  if (nodes == 1 || size <= 1) {
    *lower = 0;
    *t = 0.0;
    return;
  }
  const double u = std::min(std::max(x / (size - 1), 0.0), 1.0) * (nodes - 1);
  *lower = std::min(static_cast<int>(u), nodes - 2);
  *t = u - *lower;
}

// The least correlation of each beam regressor with its instrument for the
// instrumental-variables estimate; below it the instruments are weak and
// the beam is fitted by least squares.
constexpr double kMinInstrumentCorrelation = 0.5;

// The solution of the normal equations A x = b with x(1) = c2 held <= 0:
// on the bound the rest is solved with c2 = 0. A is symmetric for least
// squares, not for instrumental variables (then an LU).
Eigen::VectorXd SolveWithConcaveBeam(Eigen::MatrixXd a, Eigen::VectorXd b,
                                     bool symmetric) {
  auto solve = [symmetric](const Eigen::MatrixXd& m, const Eigen::VectorXd& v) {
    return symmetric ? Eigen::VectorXd(m.ldlt().solve(v))
                     : Eigen::VectorXd(m.partialPivLu().solve(v));
  };
  Eigen::VectorXd x = solve(a, b);
  if (!(x(1) > 0.0)) return x;
  a.row(1).setZero();
  a.col(1).setZero();
  a(1, 1) = 1.0;
  b(1) = 0.0;
  return solve(a, b);
}

// The share of the residual variance (scale σ over `count` samples) that
// the beam coefficients c = x(0..1) explain beyond the gains: c'S c /
// (σ² count), S the Schur complement of the gains in the normal matrix
// `a` (gains' prior included, the beam's not).
double BeamExplainedShare(const Eigen::MatrixXd& a, const Eigen::VectorXd& x,
                          double scale, int count) {
  const int g = static_cast<int>(a.rows()) - 2;
  const Eigen::MatrixXd s =
      a.topLeftCorner(2, 2) -
      a.topRightCorner(2, g) *
          a.bottomRightCorner(g, g).ldlt().solve(a.bottomLeftCorner(g, 2));
  const Eigen::Vector2d c = x.head<2>();
  return c.dot(s * c) / (scale * scale * std::max(1, count));
}

// Each sample's target and source elevation smoothed over the target
// grid, source by source: a normalized Gaussian of σ = sigma_px (the sums
// of the elevations and of the sample counts smoothed alike, so that
// pixels no source sample covers carry no weight). {0, 0} for a sample of
// no source.
std::vector<std::array<float, 2>> SmoothedElevations(
    double sigma_px, int rows, int cols, int num_sources,
    const std::vector<BeamSample>& samples, int num_threads) {
  auto pixel = [rows, cols](const BeamSample& b) {
    const int i = std::clamp(static_cast<int>(std::lround(b.row)), 0, rows - 1);
    const int j = std::clamp(static_cast<int>(std::lround(b.col)), 0, cols - 1);
    return static_cast<size_t>(i) * cols + j;
  };
  // Per source: the sample count, target and source elevation images,
  // summed per pixel, then smoothed (one image per task).
  std::vector<Image> images(3 * static_cast<size_t>(num_sources),
                            Image(rows, cols, 0.0f));
  for (const BeamSample& b : samples) {
    if (b.source < 0 || b.source >= num_sources) continue;
    const size_t p = pixel(b);
    images[3 * b.source].data()[p] += 1.0f;
    images[3 * b.source + 1].data()[p] += b.target_elevation_rad;
    images[3 * b.source + 2].data()[p] += b.source_elevation_rad;
  }
  ParallelFor(static_cast<int>(images.size()), num_threads,
              [&](int k) { GaussianSmooth(sigma_px, &images[k]); });
  std::vector<std::array<float, 2>> smoothed(samples.size(), {0.0f, 0.0f});
  for (size_t k = 0; k < samples.size(); ++k) {
    const BeamSample& b = samples[k];
    if (b.source < 0 || b.source >= num_sources) continue;
    const size_t p = pixel(b);
    const float count = images[3 * b.source].data()[p];
    smoothed[k] = {images[3 * b.source + 1].data()[p] / count,
                   images[3 * b.source + 2].data()[p] / count};
  }
  return smoothed;
}

}  // namespace

void GainField::Weights(double row, double col, int node[4],
                        double weight[4]) const {
  const int na = options_.azimuth_nodes;
  int r0, c0;
  double tr, tc;
  Interval(row, rows_, options_.range_nodes, &r0, &tr);
  Interval(col, cols_, na, &c0, &tc);
  const int r1 = std::min(r0 + 1, options_.range_nodes - 1);
  const int c1 = std::min(c0 + 1, na - 1);
  node[0] = r0 * na + c0;
  node[1] = r0 * na + c1;
  node[2] = r1 * na + c0;
  node[3] = r1 * na + c1;
  weight[0] = (1 - tr) * (1 - tc);
  weight[1] = (1 - tr) * tc;
  weight[2] = tr * (1 - tc);
  weight[3] = tr * tc;
}

double GainField::Gain(double row, double col) const {
  int node[4];
  double weight[4];
  Weights(row, col, node, weight);
  double g = 0.0;
  for (int m = 0; m < 4; ++m) g += weight[m] * gain_[node[m]];
  return g;
}

void GainField::Fit(const std::vector<GainSample>& samples) {
  std::fill(gain_.begin(), gain_.end(), 1.0);
  std::vector<uint8_t> inlier(samples.size(), 0);
  for (size_t k = 0; k < samples.size(); ++k) {
    inlier[k] = samples[k].target >= options_.min_intensity &&
                samples[k].warped >= options_.min_intensity;
  }
  std::vector<double> residual;
  for (int pass = 0; pass < options_.robust_passes; ++pass) {
    if (pass > 0) {
      // Outliers against the last pass's field, by its robust scale.
      residual.clear();
      for (size_t k = 0; k < samples.size(); ++k) {
        const GainSample& s = samples[k];
        if (!(s.target >= options_.min_intensity &&
              s.warped >= options_.min_intensity)) {
          continue;
        }
        residual.push_back(std::abs(s.target - Gain(s.row, s.col) * s.warped));
      }
      if (residual.empty()) break;
      // (outlier_scales × kMadToSigma) × median, the product as it always was.
      const double limit =
          options_.outlier_scales * kMadToSigma * UpperMedian(&residual);
      for (size_t k = 0; k < samples.size(); ++k) {
        const GainSample& s = samples[k];
        inlier[k] = s.target >= options_.min_intensity &&
                    s.warped >= options_.min_intensity &&
                    std::abs(s.target - Gain(s.row, s.col) * s.warped) <= limit;
      }
    }
    std::vector<double> sy(gain_.size(), 0.0), sx(sy), n(sy);
    for (size_t k = 0; k < samples.size(); ++k) {
      if (!inlier[k]) continue;
      const GainSample& s = samples[k];
      int node[4];
      double weight[4];
      Weights(s.row, s.col, node, weight);
      for (int m = 0; m < 4; ++m) {
        sy[node[m]] += weight[m] * s.target;
        sx[node[m]] += weight[m] * s.warped;
        n[node[m]] += weight[m];
      }
    }
    for (size_t k = 0; k < gain_.size(); ++k) {
      if (!(sx[k] > 0.0 && sy[k] > 0.0)) {
        gain_[k] = 1.0;
        continue;
      }
      const double shrink = n[k] / (n[k] + options_.prior_samples);
      gain_[k] = std::exp(shrink * std::log(sy[k] / sx[k]));
    }
  }
}

BeamPattern FitBeamPattern(const GainFieldOptions& options,
                           double half_aperture_rad, int rows, int cols,
                           int num_sources,
                           const std::vector<BeamSample>& samples,
                           int num_threads) {
  // The instruments' elevations: the samples' smoothed, or none.
  const bool instrumented =
      options.beam_regressor_smoothing_px > 0.0 && rows > 0 && cols > 0;
  const std::vector<std::array<float, 2>> smoothed =
      instrumented
          ? SmoothedElevations(options.beam_regressor_smoothing_px, rows, cols,
                               num_sources, samples, num_threads)
          : std::vector<std::array<float, 2>>();
  BeamPattern beam;
  beam.half_aperture_rad = half_aperture_rad;
  const GainField basis(options, rows, cols);
  const int nodes = options.range_nodes * options.azimuth_nodes;
  const int n = 2 + num_sources * nodes;  // c1, c2, log gains per source
  const double h = half_aperture_rad;
  // The sample's regressors: 2 beam terms and its source's 4 nodes (index
  // into the unknowns, weight).
  struct Row {
    double d[6];
    int index[6];
  };
  // Δu and Δ(u²) of a target and a source elevation.
  auto beam_terms = [h](float target_rad, float source_rad, double d[2]) {
    const double ut = target_rad / h;
    const double us = source_rad / h;
    d[0] = ut - us;
    d[1] = ut * ut - us * us;
  };
  auto regressors = [&](const BeamSample& s, Row* r) {
    beam_terms(s.target_elevation_rad, s.source_elevation_rad, r->d);
    r->index[0] = 0;
    r->index[1] = 1;
    int node[4];
    double weight[4];
    basis.Weights(s.row, s.col, node, weight);
    for (int m = 0; m < 4; ++m) {
      r->index[2 + m] = 2 + s.source * nodes + node[m];
      r->d[2 + m] = weight[m];
    }
  };
  auto predict = [](const Row& r, const Eigen::VectorXd& x) {
    double v = 0.0;
    for (int m = 0; m < 6; ++m) v += r.d[m] * x(r.index[m]);
    return v;
  };
  // Usable samples (inside the signal in both views), with instruments the
  // instruments of their beam terms (the gains' regressors are their own),
  // and their log ratios.
  struct BeamTerms {
    double d[2];
  };
  std::vector<Row> rows_of;
  std::vector<BeamTerms> instruments_of;
  std::vector<double> z;
  rows_of.reserve(samples.size());
  z.reserve(samples.size());
  for (size_t k = 0; k < samples.size(); ++k) {
    const BeamSample& s = samples[k];
    if (!(s.source >= 0 && s.source < num_sources &&
          s.target >= options.min_intensity &&
          s.warped >= options.min_intensity)) {
      continue;
    }
    Row r;
    regressors(s, &r);
    rows_of.push_back(r);
    if (instrumented) {
      BeamTerms q;
      beam_terms(smoothed[k][0], smoothed[k][1], q.d);
      instruments_of.push_back(q);
    }
    z.push_back(std::log(double(s.target) / s.warped));
  }
  if (rows_of.size() < 3) return beam;
  // Weak instruments (elevations with little structure beyond the noise)
  // make the estimate unstable: then least squares.
  auto correlation = [&](int m) {
    double sx = 0, sq = 0, sxx = 0, sqq = 0, sxq = 0;
    for (size_t k = 0; k < rows_of.size(); ++k) {
      const double a = rows_of[k].d[m], q = instruments_of[k].d[m];
      sx += a;
      sq += q;
      sxx += a * a;
      sqq += q * q;
      sxq += a * q;
    }
    const double count = static_cast<double>(rows_of.size());
    const double vx = sxx - sx * sx / count, vq = sqq - sq * sq / count;
    return vx > 0.0 && vq > 0.0 ? (sxq - sx * sq / count) / std::sqrt(vx * vq)
                                : 0.0;
  };
  const bool use_instruments =
      instrumented &&
      std::min(correlation(0), correlation(1)) >= kMinInstrumentCorrelation;
  std::vector<uint8_t> inlier(rows_of.size(), 1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<double> residual(rows_of.size());
  // The last pass's normal matrix X'X, without beam prior (the nested-model
  // test's information), and the estimator's Z'X (Z the instruments).
  Eigen::MatrixXd a, za;
  for (int pass = 0; pass < options.robust_passes; ++pass) {
    // The residuals' robust scale at the last pass's estimate (zero at the
    // first), and from the second pass the outliers against it.
    for (size_t k = 0; k < rows_of.size(); ++k) {
      residual[k] = std::abs(z[k] - predict(rows_of[k], x));
    }
    const double scale = std::max(1e-6, ZeroCentredScale(residual));
    if (pass > 0) {
      for (size_t k = 0; k < rows_of.size(); ++k) {
        inlier[k] = residual[k] <= options.outlier_scales * scale;
      }
    }
    a = Eigen::MatrixXd::Zero(n, n);
    za = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
    for (size_t k = 0; k < rows_of.size(); ++k) {
      if (!inlier[k]) continue;
      const Row& r = rows_of[k];
      for (int i = 0; i < 6; ++i) {
        const double q =
            use_instruments && i < 2 ? instruments_of[k].d[i] : r.d[i];
        b(r.index[i]) += q * z[k];
        for (int j = 0; j < 6; ++j) {
          a(r.index[i], r.index[j]) += r.d[i] * r.d[j];
          if (use_instruments) za(r.index[i], r.index[j]) += q * r.d[j];
        }
      }
    }
    // The priors in the same units (sample residuals): σ²/τ² on c1, c2;
    // prior_samples on each log gain (as GainField's shrinkage).
    const double prior =
        scale * scale / (options.beam_prior_sd * options.beam_prior_sd);
    for (int m = 2; m < n; ++m) a(m, m) += options.prior_samples + 1e-9;
    Eigen::MatrixXd with_prior = a;
    if (use_instruments) {
      for (int m = 2; m < n; ++m) za(m, m) += options.prior_samples + 1e-9;
      with_prior = za;
    }
    with_prior(0, 0) += prior;
    with_prior(1, 1) += prior;
    x = SolveWithConcaveBeam(std::move(with_prior), b, !use_instruments);
    if (!x.allFinite()) return beam;
  }
  // The nested-model test, at the final pass's inliers and scale.
  std::vector<double> kept;
  for (size_t k = 0; k < rows_of.size(); ++k) {
    if (inlier[k]) kept.push_back(std::abs(z[k] - predict(rows_of[k], x)));
  }
  if (kept.empty()) return beam;
  const int num_kept = static_cast<int>(kept.size());
  const double scale = std::max(1e-6, ZeroCentredScale(std::move(kept)));
  if (!(BeamExplainedShare(a, x, scale, num_kept) >=
        options.beam_min_explained_share)) {
    return beam;
  }
  beam.c1 = x(0);
  beam.c2 = x(1);
  return beam;
}

}  // namespace fls3d
