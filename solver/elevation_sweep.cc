#include "solver/elevation_sweep.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/enum_names.h"
#include "solver/inverse_warp.h"
#include "util/check_error.h"
#include "util/thread_pool.h"

namespace fls3d {

namespace {

constexpr EnumNames<SweepCost, 2> kSweepCostNames = {{
    {SweepCost::kL1, "l1"},
    {SweepCost::kZncc, "zncc"},
}};

}  // namespace

const char* ToString(SweepCost cost) { return NameOf(kSweepCostNames, cost); }

bool SweepCostFromString(const std::string& name, SweepCost* cost,
                         std::string* error) {
  return ValueOf(kSweepCostNames, "sweep_cost", name, cost, error);
}

bool ElevationSweepOptions::Check(std::string* error) const {
  using check::Fail;
  if (num_hypotheses < 2) {
    return Fail(error, "num_hypotheses = " + std::to_string(num_hypotheses) +
                           " must be >= 2");
  }
  if (window_radius < 0) {
    return Fail(error, "window_radius = " + std::to_string(window_radius) +
                           " must be >= 0");
  }
  if (num_threads < 1) {
    return Fail(error, "num_threads = " + std::to_string(num_threads) +
                           " must be >= 1");
  }
  SweepCost known;
  if (!SweepCostFromString(ToString(cost), &known, nullptr)) {
    return Fail(error, "cost = " + std::to_string(static_cast<int>(cost)) +
                           " is not a SweepCost");
  }
  if (zncc_radius < 1) {
    return Fail(error, "zncc_radius = " + std::to_string(zncc_radius) +
                           " must be >= 1");
  }
  if (!(zncc_min_share > 0.0 && zncc_min_share <= 1.0)) {
    return Fail(error, "zncc_min_share = " + std::to_string(zncc_min_share) +
                           " must be in (0, 1]");
  }
  return true;
}

void FindSeenPixels(const ElevationSweepOptions& options,
                    const ElevationProblemData& data, Mask* seen) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const double bound = sonar.max_elevation_rad();
  const int k_count = options.num_hypotheses;
  std::vector<InverseWarp> warps;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
  }
  *seen = Mask(rows, cols);
  ParallelFor(rows, options.num_threads, [&](int i) {
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      if (!data.mask[p]) continue;
      for (int k = 0; k < k_count && !(*seen)[p]; ++k) {
        const double phi = -bound + k * 2.0 * bound / (k_count - 1);
        for (const InverseWarp& warp : warps) {
          if (warp.Sees(i, j, phi)) {
            (*seen)[p] = 1;
            break;
          }
        }
      }
    }
  });
}

namespace {

// The hypotheses φ_k = -bound + k step, k < K, with their cosines and sines
// for the warps.
std::vector<ElevationCosSin> HypothesisElevations(
    const ElevationSweepOptions& options, const SonarModel& sonar) {
  const double bound = sonar.max_elevation_rad();
  const double step = 2.0 * bound / (options.num_hypotheses - 1);
  std::vector<ElevationCosSin> elevations;
  for (int k = 0; k < options.num_hypotheses; ++k) {
    elevations.emplace_back(-bound + k * step);
  }
  return elevations;
}

// Per mask pixel p and hypothesis k, cost[p * K + k]: the mean over the
// sources of source_cost(s, i, j, k, &c), where it returns true (the source
// sees the hypothesis); a hypothesis no source sees costs 1, the largest of
// either cost (intensities in [0, 1]), so that it loses against any seen
// one but the pixel is still defined. Counts the seen hypotheses.
template <typename SourceCost>
std::vector<float> MeanHypothesisCosts(const ElevationSweepOptions& options,
                                       const ElevationProblemData& data,
                                       SourceCost source_cost,
                                       std::vector<int>* num_valid_hypotheses) {
  const int rows = data.target.rows(), cols = data.target.cols();
  const int k_count = options.num_hypotheses;
  constexpr float kUnseenCost = 1.0f;
  const size_t n = static_cast<size_t>(rows) * cols;
  std::vector<float> cost(n * k_count, kUnseenCost);
  num_valid_hypotheses->assign(n, 0);
  ParallelFor(rows, options.num_threads, [&](int i) {
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      if (!data.mask[p]) continue;
      for (int k = 0; k < k_count; ++k) {
        double sum = 0.0, c;
        int seen = 0;
        for (size_t s = 0; s < data.sources.size(); ++s) {
          if (source_cost(s, i, j, k, &c)) {
            sum += c;
            ++seen;
          }
        }
        if (seen > 0) {
          cost[p * k_count + k] = static_cast<float>(sum / seen);
          ++(*num_valid_hypotheses)[p];
        }
      }
    }
  });
  return cost;
}

// The photometric L1 error |I_t - Ĩ_s| per source and hypothesis.
std::vector<float> L1HypothesisCosts(const ElevationSweepOptions& options,
                                     const ElevationProblemData& data,
                                     std::vector<int>* num_valid_hypotheses) {
  const SonarModel& sonar = *data.sonar;
  const std::vector<ElevationCosSin> elevations =
      HypothesisElevations(options, sonar);
  std::vector<InverseWarp> warps;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
  }
  return MeanHypothesisCosts(
      options, data,
      [&](size_t s, int i, int j, int k, double* cost) {
        double intensity;
        if (!warps[s].WarpAndSample(data.sources[s].image, i, j, elevations[k],
                                    &intensity)) {
          return false;
        }
        *cost = std::abs(data.target(i, j) - intensity);
        return true;
      },
      num_valid_hypotheses);
}

// Per mask pixel p and hypothesis k, samples[p * K + k]: the source's
// intensity warped from p at φ_k, NaN where the warp leaves the fan.
std::vector<float> WarpedSamples(const ElevationSweepOptions& options,
                                 const ElevationProblemData& data,
                                 const ElevationSource& source) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const int k_count = options.num_hypotheses;
  const std::vector<ElevationCosSin> elevations =
      HypothesisElevations(options, sonar);
  const InverseWarp warp(sonar, source.source_from_target);
  std::vector<float> samples(static_cast<size_t>(rows) * cols * k_count,
                             std::numeric_limits<float>::quiet_NaN());
  ParallelFor(rows, options.num_threads, [&](int i) {
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      if (!data.mask[p]) continue;
      for (int k = 0; k < k_count; ++k) {
        double intensity;
        if (warp.WarpAndSample(source.image, i, j, elevations[k], &intensity)) {
          samples[p * k_count + k] = static_cast<float>(intensity);
        }
      }
    }
  });
  return samples;
}

// The six sums of a ZNCC patch (n, Σt, Σw, Σt², Σw², Σtw), or of a column
// of it, over its target mask pixels whose sample is seen, at one hypothesis.
struct PatchSums {
  double n = 0, t = 0, w = 0, tt = 0, ww = 0, tw = 0;

  // A mask pixel's target intensity and its sample, NaN where not seen. Σw²
  // adds the float product w * w, as the sums have always been formed.
  void AddPixel(double target, float sample) {
    if (std::isnan(sample)) return;
    n += 1;
    t += target, w += sample, tt += target * target;
    ww += sample * sample, tw += target * sample;
  }
  void Add(const PatchSums& o) {
    n += o.n;
    t += o.t, w += o.w, tt += o.tt, ww += o.ww, tw += o.tw;
  }
};

// The ZNCC of a patch from its sums; a patch without contrast (in either
// image) correlates 0, so that it neither wins nor loses.
double Zncc(const PatchSums& s) {
  const double var_t = s.tt - s.t * s.t / s.n, var_w = s.ww - s.w * s.w / s.n;
  // Below an intensity spread of 1e-4 per pixel a patch has no contrast.
  constexpr double kMinVariancePerPixel = 1e-8;
  if (var_t <= kMinVariancePerPixel * s.n ||
      var_w <= kMinVariancePerPixel * s.n) {
    return 0.0;
  }
  return (s.tw - s.t * s.w / s.n) / std::sqrt(var_t * var_w);
}

// The first pass of the separable patch sums, for the patches centred on row
// i: per column j and hypothesis k, sums[j * K + k] over the rows i - r to
// i + r (clipped at the border).
std::vector<PatchSums> ColumnSums(const ElevationProblemData& data,
                                  const std::vector<float>& samples, int i,
                                  int k_count, int r) {
  const int rows = data.target.rows(), cols = data.target.cols();
  std::vector<PatchSums> sums(static_cast<size_t>(cols) * k_count);
  for (int j = 0; j < cols; ++j) {
    PatchSums* column = &sums[static_cast<size_t>(j) * k_count];
    for (int ii = std::max(i - r, 0); ii <= std::min(i + r, rows - 1); ++ii) {
      const size_t q = static_cast<size_t>(ii) * cols + j;
      if (!data.mask[q]) continue;
      const double t = data.target(ii, j);
      const float* w = &samples[q * k_count];
      for (int k = 0; k < k_count; ++k) column[k].AddPixel(t, w[k]);
    }
  }
  return sums;
}

// Per mask pixel p and hypothesis k, costs[p * K + k]: (1 - ZNCC) / 2 in
// [0, 1] of the patch of radius r around p, target mask pixels against their
// samples; NaN where the centre is not seen or fewer than min_count patch
// pixels are. Summing each patch afresh at every pixel and hypothesis was a
// tenth of a solve: the sums are separable, columns then rows, and k is
// innermost so that each pass reads the samples in order.
std::vector<double> PatchZnccCosts(const ElevationSweepOptions& options,
                                   const ElevationProblemData& data,
                                   const std::vector<float>& samples,
                                   int min_count) {
  const int cols = data.target.cols();
  const int k_count = options.num_hypotheses;
  const int r = options.zncc_radius;
  std::vector<double> costs(samples.size(),
                            std::numeric_limits<double>::quiet_NaN());
  ParallelFor(data.target.rows(), options.num_threads, [&](int i) {
    const std::vector<PatchSums> columns =
        ColumnSums(data, samples, i, k_count, r);
    std::vector<PatchSums> patch(k_count);
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      if (!data.mask[p]) continue;
      std::fill(patch.begin(), patch.end(), PatchSums());
      for (int jj = std::max(j - r, 0); jj <= std::min(j + r, cols - 1); ++jj) {
        const PatchSums* column = &columns[static_cast<size_t>(jj) * k_count];
        for (int k = 0; k < k_count; ++k) patch[k].Add(column[k]);
      }
      for (int k = 0; k < k_count; ++k) {
        const size_t centre = p * k_count + k;
        if (std::isnan(samples[centre]) || patch[k].n < min_count) continue;
        costs[centre] = 0.5 * (1.0 - Zncc(patch[k]));
      }
    }
  });
  return costs;
}

// The cost (1 - ZNCC) / 2 per source and hypothesis, where the source's
// patch counts.
std::vector<float> ZnccHypothesisCosts(const ElevationSweepOptions& options,
                                       const ElevationProblemData& data,
                                       std::vector<int>* num_valid_hypotheses) {
  const int k_count = options.num_hypotheses;
  const int r = options.zncc_radius;
  const int min_count =
      std::max(2, static_cast<int>(std::ceil(options.zncc_min_share *
                                             (2 * r + 1) * (2 * r + 1))));
  std::vector<std::vector<double>> costs;
  for (const ElevationSource& s : data.sources) {
    costs.push_back(PatchZnccCosts(options, data,
                                   WarpedSamples(options, data, s), min_count));
  }
  return MeanHypothesisCosts(
      options, data,
      [&](size_t s, int i, int j, int k, double* cost) {
        const size_t p = static_cast<size_t>(i) * data.target.cols() + j;
        *cost = costs[s][p * k_count + k];
        return !std::isnan(*cost);
      },
      num_valid_hypotheses);
}

// The costs summed along each row over the window's columns (mask pixels
// only): the first pass of the separable box aggregation.
std::vector<float> SumAlongRows(const ElevationSweepOptions& options,
                                const ElevationProblemData& data,
                                const std::vector<float>& cost) {
  const int rows = data.sonar->rows(), cols = data.sonar->cols();
  const int k_count = options.num_hypotheses;
  const int radius = options.window_radius;
  std::vector<float> horizontal(cost.size(), 0.0f);
  ParallelFor(rows, options.num_threads, [&](int i) {
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      for (int dj = -radius; dj <= radius; ++dj) {
        const int jj = j + dj;
        if (jj < 0 || jj >= cols) continue;
        const size_t q = static_cast<size_t>(i) * cols + jj;
        if (!data.mask[q]) continue;
        for (int k = 0; k < k_count; ++k) {
          horizontal[p * k_count + k] += cost[q * k_count + k];
        }
      }
    }
  });
  return horizontal;
}

// The hypothesis of least window cost, refined by the parabola through its
// neighbours' costs: its index in hypothesis steps, fractional.
double SubStepMinimum(const std::vector<float>& window) {
  const int k_count = static_cast<int>(window.size());
  const int best = static_cast<int>(
      std::min_element(window.begin(), window.end()) - window.begin());
  double offset = 0.0;
  if (best > 0 && best < k_count - 1) {
    const double a = window[best - 1], b = window[best], c = window[best + 1];
    const double curvature = a - 2.0 * b + c;
    if (curvature > 0.0) offset = 0.5 * (a - c) / curvature;
  }
  return best + offset;
}

}  // namespace

void SweepElevation(const ElevationSweepOptions& options,
                    const ElevationProblemData& data,
                    ElevationSweepResult* result) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const int k_count = options.num_hypotheses;
  const double bound = sonar.max_elevation_rad();
  const double step = 2.0 * bound / (k_count - 1);
  const std::vector<float> cost =
      options.cost == SweepCost::kZncc
          ? ZnccHypothesisCosts(options, data, &result->num_valid_hypotheses)
          : L1HypothesisCosts(options, data, &result->num_valid_hypotheses);
  // Box aggregation over mask pixels: separable sums, rows then columns.
  const std::vector<float> horizontal = SumAlongRows(options, data, cost);
  const int radius = options.window_radius;
  result->elevation_rad =
      Image(rows, cols, std::numeric_limits<float>::quiet_NaN());
  result->seen = Mask(rows, cols);
  ParallelFor(rows, options.num_threads, [&](int i) {
    std::vector<float> window(k_count);
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      if (!data.mask[p] || result->num_valid_hypotheses[p] == 0) continue;
      std::fill(window.begin(), window.end(), 0.0f);
      for (int di = -radius; di <= radius; ++di) {
        const int ii = i + di;
        if (ii < 0 || ii >= rows) continue;
        const size_t q = static_cast<size_t>(ii) * cols + j;
        for (int k = 0; k < k_count; ++k) {
          window[k] += horizontal[q * k_count + k];
        }
      }
      const double phi = -bound + SubStepMinimum(window) * step;
      result->elevation_rad(i, j) =
          static_cast<float>(std::min(std::max(phi, -bound), bound));
      result->seen[p] = 1;
    }
  });
}

}  // namespace fls3d
