#include "solver/photometric_fit.h"

#include <algorithm>
#include <cmath>

#include "util/check_error.h"

namespace fls3d {

namespace {

// One target pixel seen from one source, before any gain: the target and
// raw warped intensities and the point's elevation in both views.
struct ModelSample {
  int source;
  float row, col;
  float target, raw;
  float target_elevation_rad, source_elevation_rad;
};

// Fits one gain field per source and, with `with_beam`, the frame's beam
// pattern: the beam jointly with log gain fields (FitBeamPattern), then the
// fields by their own robust fit on the beam-corrected intensities.
void FitModel(const GainFieldOptions& options, int rows, int cols,
              int num_sources, double half_aperture_rad,
              const std::vector<ModelSample>& samples, bool with_beam,
              std::vector<GainField>* fields, BeamPattern* beam) {
  fields->assign(num_sources, GainField(options, rows, cols));
  *beam = BeamPattern();
  beam->half_aperture_rad = half_aperture_rad;
  if (with_beam) {
    std::vector<BeamSample> beam_samples;
    beam_samples.reserve(samples.size());
    for (const ModelSample& m : samples) {
      beam_samples.push_back({m.source, m.row, m.col, m.target, m.raw,
                              m.target_elevation_rad, m.source_elevation_rad});
    }
    *beam = FitBeamPattern(options, half_aperture_rad, rows, cols, num_sources,
                           beam_samples);
  }
  std::vector<std::vector<GainSample>> gain_samples(num_sources);
  for (const ModelSample& m : samples) {
    const double b = beam->identity()
                         ? 1.0
                         : beam->Ratio<double>(m.target_elevation_rad,
                                               m.source_elevation_rad);
    gain_samples[m.source].push_back(
        {m.row, m.col, m.target, static_cast<float>(b * m.raw)});
  }
  for (int s = 0; s < num_sources; ++s) (*fields)[s].Fit(gain_samples[s]);
}

}  // namespace

void FitGainFields(const GainFieldOptions& options,
                   const ElevationProblemData& data,
                   const std::vector<InverseWarp>& warps, WarpCache* cache,
                   std::vector<GainField>* fields) {
  const int rows = data.sonar->rows(), cols = data.sonar->cols();
  const int num_sources = cache->num_sources();
  // Raw warped intensities at the current elevations, before any gain.
  cache->Update();
  std::vector<ModelSample> samples;
  samples.reserve(static_cast<size_t>(cache->num_pixels()) * num_sources);
  for (int s = 0; s < num_sources; ++s) {
    for (int v = 0; v < cache->num_pixels(); ++v) {
      const WarpCache::Pixel& p = cache->pixel(v);
      const WarpedPixel<double> w =
          warps[s].Warp(p.row, p.col, *p.elevation_rad);
      if (!w.inside) continue;
      samples.push_back(
          {s, static_cast<float>(p.row), static_cast<float>(p.col),
           data.target(p.row, p.col),
           static_cast<float>(cache->raw_intensity(cache->Slot(v, s))),
           static_cast<float>(*p.elevation_rad),
           static_cast<float>(w.elevation_rad)});
    }
  }
  // The motion refinement's warp path has no beam term (warp_cache.h).
  const bool with_beam = options.beam_pattern && !cache->motion_enabled();
  BeamPattern beam;
  FitModel(options, rows, cols, num_sources, data.sonar->max_elevation_rad(),
           samples, with_beam, fields, &beam);
  std::vector<double> slot_gain(
      static_cast<size_t>(cache->num_pixels()) * num_sources, 1.0);
  for (int s = 0; s < num_sources; ++s) {
    for (int v = 0; v < cache->num_pixels(); ++v) {
      const WarpCache::Pixel& p = cache->pixel(v);
      slot_gain[cache->Slot(v, s)] = (*fields)[s].Gain(p.row, p.col);
    }
  }
  cache->SetPhotometricModel(std::move(slot_gain), beam);
}

bool PhotometricFitOptions::Check(std::string* error) const {
  using check::Fail;
  using check::Num;
  if (!(max_scale_ratio > 0.0) || !std::isfinite(max_scale_ratio)) {
    return Fail(error,
                "max_scale_ratio = " + Num(max_scale_ratio) + " must be > 0");
  }
  if (!(max_flat_share > 0.0 && max_flat_share <= 1.0)) {
    return Fail(error, "max_flat_share = " + Num(max_flat_share) +
                           " must be in (0, 1]");
  }
  if (window_radius < 0 || window_radius > 64) {
    return Fail(error, "window_radius = " + std::to_string(window_radius) +
                           " must be in [0, 64]");
  }
  return true;
}

namespace {

double RobustScale(std::vector<double> v) {
  if (v.empty()) return 0.0;
  for (double& x : v) x = std::abs(x);
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return 1.4826 * v[v.size() / 2];
}

// Sum of the finite values of `cost` over the (2R+1)² window at (i, j).
double WindowSum(const std::vector<double>& cost, int rows, int cols, int i,
                 int j, int radius) {
  double sum = 0.0;
  for (int r = std::max(0, i - radius); r <= std::min(rows - 1, i + radius);
       ++r) {
    for (int c = std::max(0, j - radius); c <= std::min(cols - 1, j + radius);
         ++c) {
      const double v = cost[static_cast<size_t>(r) * cols + c];
      if (std::isfinite(v)) sum += v;
    }
  }
  return sum;
}

// Per pixel, the mean over the sources seeing it of |y - g b x| at
// elevation `phi` (NaN where no source sees it or it is unsolved; b the
// beam ratio), and the residuals.
void PixelCosts(const ElevationProblemData& data,
                const std::vector<InverseWarp>& warps,
                const std::vector<GainField>& fields, const BeamPattern& beam,
                const Image& elevation_rad, bool flat,
                std::vector<double>* cost, std::vector<double>* residuals) {
  const int rows = data.sonar->rows(), cols = data.sonar->cols();
  cost->assign(static_cast<size_t>(rows) * cols, std::nan(""));
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const double solved = elevation_rad(i, j);
      if (!data.mask[static_cast<size_t>(i) * cols + j] ||
          !std::isfinite(solved)) {
        continue;
      }
      const double phi = flat ? 0.0 : solved;
      double sum = 0.0;
      int seen = 0;
      for (size_t s = 0; s < warps.size(); ++s) {
        double x;
        WarpedPixel<double> w;
        if (!warps[s].WarpAndSample(data.sources[s].image, i, j, phi, &x, &w)) {
          continue;
        }
        double g = fields.empty() ? 1.0 : fields[s].Gain(i, j);
        if (!beam.identity()) g *= beam.Ratio(phi, w.elevation_rad);
        const double e = data.target(i, j) - g * x;
        if (residuals != nullptr) residuals->push_back(e);
        sum += std::abs(e);
        ++seen;
      }
      if (seen > 0) (*cost)[static_cast<size_t>(i) * cols + j] = sum / seen;
    }
  }
}

}  // namespace

PhotometricFit AssessPhotometricFit(const PhotometricFitOptions& options,
                                    const GainFieldOptions* gains,
                                    const ElevationProblemData& data,
                                    const Image& elevation_rad) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  std::vector<InverseWarp> warps;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
  }
  std::vector<GainField> fields;
  BeamPattern beam;
  if (gains != nullptr) {
    std::vector<ModelSample> samples;
    for (size_t s = 0; s < warps.size(); ++s) {
      for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) {
          const double phi = elevation_rad(i, j);
          double x;
          WarpedPixel<double> w;
          if (!data.mask[static_cast<size_t>(i) * cols + j] ||
              !std::isfinite(phi) ||
              !warps[s].WarpAndSample(data.sources[s].image, i, j, phi, &x,
                                      &w)) {
            continue;
          }
          samples.push_back({static_cast<int>(s), static_cast<float>(i),
                             static_cast<float>(j), data.target(i, j),
                             static_cast<float>(x), static_cast<float>(phi),
                             static_cast<float>(w.elevation_rad)});
        }
      }
    }
    FitModel(*gains, rows, cols, static_cast<int>(warps.size()),
             sonar.max_elevation_rad(), samples, gains->beam_pattern, &fields,
             &beam);
  }
  PhotometricFit fit;
  std::vector<double> cost, flat_cost, residuals;
  PixelCosts(data, warps, fields, beam, elevation_rad, false, &cost,
             &residuals);
  PixelCosts(data, warps, fields, beam, elevation_rad, true, &flat_cost,
             nullptr);
  fit.residual_scale = RobustScale(residuals);
  std::vector<double> steps;
  for (int i = 0; i + 1 < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      if (data.mask[static_cast<size_t>(i) * cols + j] &&
          data.mask[static_cast<size_t>(i + 1) * cols + j]) {
        steps.push_back(data.target(i + 1, j) - data.target(i, j));
      }
    }
  }
  fit.noise_floor = RobustScale(steps) / std::sqrt(2.0);
  fit.scale_ratio =
      fit.noise_floor > 0.0
          ? fit.residual_scale / (std::sqrt(2.0) * fit.noise_floor)
          : 0.0;
  int flat = 0;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      if (!std::isfinite(cost[static_cast<size_t>(i) * cols + j])) continue;
      ++fit.num_pixels;
      const int r = options.window_radius;
      if (WindowSum(cost, rows, cols, i, j, r) >=
          WindowSum(flat_cost, rows, cols, i, j, r)) {
        ++flat;
      }
    }
  }
  fit.flat_share = fit.num_pixels > 0 ? double(flat) / fit.num_pixels : 0.0;
  fit.poor = fit.num_pixels == 0 || fit.scale_ratio > options.max_scale_ratio ||
             fit.flat_share > options.max_flat_share;
  return fit;
}

FrameVerdict VerdictWithFit(FrameVerdict verdict, const PhotometricFit& fit) {
  if (fit.poor &&
      (verdict == FrameVerdict::kEffective || verdict == FrameVerdict::kWeak)) {
    return FrameVerdict::kUnexplained;
  }
  return verdict;
}

}  // namespace fls3d
