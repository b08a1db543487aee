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
  const double bound = sonar.max_elevation_rad();
  const double step = 2.0 * bound / (options.num_hypotheses - 1);
  std::vector<InverseWarp> warps;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
  }
  return MeanHypothesisCosts(
      options, data,
      [&](size_t s, int i, int j, int k, double* cost) {
        double intensity;
        if (!warps[s].WarpAndSample(data.sources[s].image, i, j,
                                    -bound + k * step, &intensity)) {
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
  const double bound = sonar.max_elevation_rad();
  const double step = 2.0 * bound / (k_count - 1);
  const InverseWarp warp(sonar, source.source_from_target);
  std::vector<float> samples(static_cast<size_t>(rows) * cols * k_count,
                             std::numeric_limits<float>::quiet_NaN());
  ParallelFor(rows, options.num_threads, [&](int i) {
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      if (!data.mask[p]) continue;
      for (int k = 0; k < k_count; ++k) {
        double intensity;
        if (warp.WarpAndSample(source.image, i, j, -bound + k * step,
                               &intensity)) {
          samples[p * k_count + k] = static_cast<float>(intensity);
        }
      }
    }
  });
  return samples;
}

// The ZNCC of the patch of radius r around (i, j) at hypothesis k: target
// mask pixels against their samples. False when the centre is not seen or
// fewer than min_count patch pixels are; a patch without contrast (in
// either image) correlates 0, so that it neither wins nor loses.
bool PatchZncc(const ElevationProblemData& data,
               const std::vector<float>& samples, int i, int j, int k,
               int k_count, int r, int min_count, double* zncc) {
  const int rows = data.target.rows(), cols = data.target.cols();
  const size_t centre = (static_cast<size_t>(i) * cols + j) * k_count + k;
  if (std::isnan(samples[centre])) return false;
  double n = 0, st = 0, sw = 0, stt = 0, sww = 0, stw = 0;
  for (int ii = std::max(i - r, 0); ii <= std::min(i + r, rows - 1); ++ii) {
    for (int jj = std::max(j - r, 0); jj <= std::min(j + r, cols - 1); ++jj) {
      const size_t q = static_cast<size_t>(ii) * cols + jj;
      const float w = samples[q * k_count + k];
      if (!data.mask[q] || std::isnan(w)) continue;
      const double t = data.target(ii, jj);
      n += 1;
      st += t, sw += w, stt += t * t, sww += w * w, stw += t * w;
    }
  }
  if (n < min_count) return false;
  const double var_t = stt - st * st / n, var_w = sww - sw * sw / n;
  // Below an intensity spread of 1e-4 per pixel a patch has no contrast.
  constexpr double kMinVariancePerPixel = 1e-8;
  if (var_t <= kMinVariancePerPixel * n || var_w <= kMinVariancePerPixel * n) {
    *zncc = 0.0;
  } else {
    *zncc = (stw - st * sw / n) / std::sqrt(var_t * var_w);
  }
  return true;
}

// The cost (1 - ZNCC) / 2 in [0, 1] per source and hypothesis, where the
// source's patch counts.
std::vector<float> ZnccHypothesisCosts(const ElevationSweepOptions& options,
                                       const ElevationProblemData& data,
                                       std::vector<int>* num_valid_hypotheses) {
  const int k_count = options.num_hypotheses;
  const int r = options.zncc_radius;
  const int min_count =
      std::max(2, static_cast<int>(std::ceil(options.zncc_min_share *
                                             (2 * r + 1) * (2 * r + 1))));
  std::vector<std::vector<float>> samples;
  for (const ElevationSource& s : data.sources) {
    samples.push_back(WarpedSamples(options, data, s));
  }
  return MeanHypothesisCosts(
      options, data,
      [&](size_t s, int i, int j, int k, double* cost) {
        double zncc;
        if (!PatchZncc(data, samples[s], i, j, k, k_count, r, min_count,
                       &zncc)) {
          return false;
        }
        *cost = 0.5 * (1.0 - zncc);
        return true;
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
