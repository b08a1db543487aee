#include "solver/photometric_fit.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "util/check_error.h"
#include "util/statistics.h"
#include "util/thread_pool.h"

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
              int num_threads, std::vector<GainField>* fields,
              BeamPattern* beam) {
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
                           beam_samples, num_threads);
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
  ParallelFor(num_sources, num_threads,
              [&](int s) { (*fields)[s].Fit(gain_samples[s]); });
}

}  // namespace

void FitGainFields(const GainFieldOptions& options,
                   const ElevationProblemData& data,
                   const std::vector<InverseWarp>& warps, WarpCache* cache,
                   std::vector<GainField>* fields, int num_threads) {
  const int rows = data.sonar->rows(), cols = data.sonar->cols();
  const int num_sources = cache->num_sources();
  // The motion refinement's warp path has no beam term (warp_cache.h).
  const bool motion = cache->motion_enabled();
  const bool with_beam = options.beam_pattern && !motion;
  // Warped intensities at the current elevations, with the compensation
  // (if any) but before the model's gains: the model multiplies those, so
  // fitted on the raw ones it would undo the compensation's part twice.
  // The same warp says which source sees each slot and, for the beam's
  // fit, at which source elevation: no second warp of the frame.
  cache->RecordSourceElevations(with_beam);
  cache->Update();
  cache->RecordSourceElevations(false);
  std::vector<ModelSample> samples;
  samples.reserve(static_cast<size_t>(cache->num_pixels()) * num_sources);
  for (int s = 0; s < num_sources; ++s) {
    for (int v = 0; v < cache->num_pixels(); ++v) {
      const WarpCache::Pixel& p = cache->pixel(v);
      const int slot = cache->Slot(v, s);
      const bool seen = motion ? warps[s].Sees(p.row, p.col, *p.elevation_rad)
                               : cache->inside(slot);
      if (!seen) continue;
      const double source_elevation_rad =
          with_beam ? cache->source_elevation_rad(slot) : 0.0;
      samples.push_back({s, static_cast<float>(p.row),
                         static_cast<float>(p.col), data.target(p.row, p.col),
                         static_cast<float>(cache->compensated_intensity(slot)),
                         static_cast<float>(*p.elevation_rad),
                         static_cast<float>(source_elevation_rad)});
    }
  }
  BeamPattern beam;
  FitModel(options, rows, cols, num_sources, data.sonar->max_elevation_rad(),
           samples, with_beam, num_threads, fields, &beam);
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

// Every mask pixel with a finite solved elevation warped into every source,
// at its solved elevation or at 0 (`flat`): the sample (NaN where the
// source does not see it) and the point's elevation in the source. One warp
// per pixel and source serves the gain fit and the cost.
struct WarpedSamples {
  std::vector<std::vector<double>> intensity, source_elevation_rad;
};

WarpedSamples WarpAll(const ElevationProblemData& data,
                      const std::vector<InverseWarp>& warps,
                      const Image& elevation_rad, bool flat, int num_threads) {
  const int rows = data.sonar->rows(), cols = data.sonar->cols();
  const size_t n = static_cast<size_t>(rows) * cols;
  WarpedSamples out;
  out.intensity.assign(warps.size(), std::vector<double>(n, std::nan("")));
  out.source_elevation_rad.assign(warps.size(), std::vector<double>(n, 0.0));
  ParallelFor(rows, num_threads, [&](int i) {
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      const double solved = elevation_rad(i, j);
      if (!data.mask[p] || !std::isfinite(solved)) continue;
      for (size_t s = 0; s < warps.size(); ++s) {
        double x;
        WarpedPixel<double> w;
        if (warps[s].WarpAndSample(data.sources[s].image, i, j,
                                   flat ? 0.0 : solved, &x, &w)) {
          out.intensity[s][p] = x;
          out.source_elevation_rad[s][p] = w.elevation_rad;
        }
      }
    }
  });
  return out;
}

// Per pixel, the mean over the sources seeing it of |y - g b x| (NaN where
// no source sees it or it is unsolved; b the beam ratio), and the residuals
// in row-major order.
void PixelCosts(const ElevationProblemData& data, const WarpedSamples& warped,
                const std::vector<GainField>& fields, const BeamPattern& beam,
                const Image& elevation_rad, bool flat, int num_threads,
                std::vector<double>* cost, std::vector<double>* residuals) {
  const int rows = data.sonar->rows(), cols = data.sonar->cols();
  const size_t num_sources = warped.intensity.size();
  cost->assign(static_cast<size_t>(rows) * cols, std::nan(""));
  std::vector<std::vector<double>> row_residuals(rows);
  ParallelFor(rows, num_threads, [&](int i) {
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      const double phi = flat ? 0.0 : elevation_rad(i, j);
      double sum = 0.0;
      int seen = 0;
      for (size_t s = 0; s < num_sources; ++s) {
        const double x = warped.intensity[s][p];
        if (std::isnan(x)) continue;
        double g = fields.empty() ? 1.0 : fields[s].Gain(i, j);
        if (!beam.identity()) {
          g *= beam.Ratio(phi, warped.source_elevation_rad[s][p]);
        }
        const double e = data.target(i, j) - g * x;
        row_residuals[i].push_back(e);
        sum += std::abs(e);
        ++seen;
      }
      if (seen > 0) (*cost)[p] = sum / seen;
    }
  });
  if (residuals == nullptr) return;
  for (const std::vector<double>& row : row_residuals) {
    residuals->insert(residuals->end(), row.begin(), row.end());
  }
}

// The gain fields (and beam) refitted at the solved elevations, from the
// samples there, source by source in row-major order as the solver does.
void RefitModel(const GainFieldOptions& gains, const ElevationProblemData& data,
                const WarpedSamples& warped, const Image& elevation_rad,
                int num_threads, std::vector<GainField>* fields,
                BeamPattern* beam) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  std::vector<ModelSample> samples;
  for (size_t s = 0; s < warped.intensity.size(); ++s) {
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        const size_t p = static_cast<size_t>(i) * cols + j;
        const double x = warped.intensity[s][p];
        if (std::isnan(x)) continue;
        samples.push_back(
            {static_cast<int>(s), static_cast<float>(i), static_cast<float>(j),
             data.target(i, j), static_cast<float>(x),
             static_cast<float>(elevation_rad(i, j)),
             static_cast<float>(warped.source_elevation_rad[s][p])});
      }
    }
  }
  FitModel(gains, rows, cols, static_cast<int>(warped.intensity.size()),
           sonar.max_elevation_rad(), samples, gains.beam_pattern, num_threads,
           fields, beam);
}

// How many pixels with a finite cost have a (2R+1)² window cost no lower
// than the flat map's, and how many have a finite cost.
void CountFlat(const std::vector<double>& cost,
               const std::vector<double>& flat_cost, int rows, int cols,
               int radius, int num_threads, int* flat, int* pixels) {
  std::vector<int> row_flat(rows, 0), row_pixels(rows, 0);
  ParallelFor(rows, num_threads, [&](int i) {
    for (int j = 0; j < cols; ++j) {
      if (!std::isfinite(cost[static_cast<size_t>(i) * cols + j])) continue;
      ++row_pixels[i];
      if (WindowSum(cost, rows, cols, i, j, radius) >=
          WindowSum(flat_cost, rows, cols, i, j, radius)) {
        ++row_flat[i];
      }
    }
  });
  *flat = std::accumulate(row_flat.begin(), row_flat.end(), 0);
  *pixels = std::accumulate(row_pixels.begin(), row_pixels.end(), 0);
}

}  // namespace

PhotometricFit AssessPhotometricFit(const PhotometricFitOptions& options,
                                    const GainFieldOptions* gains,
                                    const ElevationProblemData& data,
                                    const Image& elevation_rad,
                                    int num_threads) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  std::vector<InverseWarp> warps;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
  }
  const WarpedSamples at_solution =
      WarpAll(data, warps, elevation_rad, false, num_threads);
  const WarpedSamples at_flat =
      WarpAll(data, warps, elevation_rad, true, num_threads);
  std::vector<GainField> fields;
  BeamPattern beam;
  if (gains != nullptr) {
    RefitModel(*gains, data, at_solution, elevation_rad, num_threads, &fields,
               &beam);
  }
  PhotometricFit fit;
  std::vector<double> cost, flat_cost, residuals;
  PixelCosts(data, at_solution, fields, beam, elevation_rad, false, num_threads,
             &cost, &residuals);
  PixelCosts(data, at_flat, fields, beam, elevation_rad, true, num_threads,
             &flat_cost, nullptr);
  fit.residual_scale = ZeroCentredScale(residuals);
  std::vector<double> steps;
  for (int i = 0; i + 1 < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      if (data.mask[static_cast<size_t>(i) * cols + j] &&
          data.mask[static_cast<size_t>(i + 1) * cols + j]) {
        steps.push_back(data.target(i + 1, j) - data.target(i, j));
      }
    }
  }
  fit.noise_floor = ZeroCentredScale(steps) / std::sqrt(2.0);
  fit.scale_ratio =
      fit.noise_floor > 0.0
          ? fit.residual_scale / (std::sqrt(2.0) * fit.noise_floor)
          : 0.0;
  int flat = 0;
  CountFlat(cost, flat_cost, rows, cols, options.window_radius, num_threads,
            &flat, &fit.num_pixels);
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
