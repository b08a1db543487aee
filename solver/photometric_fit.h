// The photometric model's two uses outside the Ceres problem: fitting each
// source's gain field (gain_field.h) at the current elevations, and the
// self-check of how well the model explains the data after a solve
// (report.json's `fit`, fls3d diagnose's verdict).
#ifndef FLS3D_SOLVER_PHOTOMETRIC_FIT_H_
#define FLS3D_SOLVER_PHOTOMETRIC_FIT_H_

#include <string>
#include <vector>

#include "solver/elevation_problem.h"
#include "solver/frame_verdict.h"
#include "solver/gain_field.h"
#include "solver/inverse_warp.h"
#include "solver/warp_cache.h"

namespace fls3d {

// Fits one gain field per source to the cache's pixels at their current
// elevations (the pixels the source sees) and sets the cache's slot gains.
// `warps` are the cache's, one per source. The fit runs on at most
// `num_threads` threads; its result does not depend on them.
void FitGainFields(const GainFieldOptions& options,
                   const ElevationProblemData& data,
                   const std::vector<InverseWarp>& warps, WarpCache* cache,
                   std::vector<GainField>* fields, int num_threads = 1);

struct PhotometricFitOptions {
  // Poor fit: the robust residual scale above this many times the images'
  // noise floor (the residual of two views holds the noise of both, so a
  // perfect model gives ~1), or more than max_flat_share of the pixels no
  // better explained than by a flat elevation map. The ratio alone does not
  // separate good fits from poor ones, the flat share does (the figures are
  // in docs/solver_defaults.md, "The fit's self-check").
  double max_scale_ratio = 3.0;  // > 0
  double max_flat_share = 0.3;   // in (0, 1]
  int window_radius = 2;         // >= 0 [pixels], the cost's aggregation

  bool Check(std::string* error) const;
};

struct PhotometricFit {
  int num_pixels = 0;  // solved pixels seen by some source
  // 1.4826 MAD of the residuals y - g x over pixels and their sources.
  double residual_scale = 0.0;
  // The target's noise σ from neighbouring pixels along range,
  // 1.4826 MAD(ΔI) / √2 (an upper bound: texture adds to it).
  double noise_floor = 0.0;
  double scale_ratio = 0.0;  // residual_scale / (√2 noise_floor)
  // Share of the pixels whose windowed L1 cost at the solution is no lower
  // than at φ = 0 everywhere (the flat map).
  double flat_share = 0.0;
  bool poor = false;
};

// The fit of `elevation_rad` (NaN = unsolved) to the data; with `gains`
// non-null the gain fields are refitted at that elevation first (as the
// solver does), else the intensities are compared as they are. Its warps
// and costs run on `num_threads` of the shared pool (the figures do not
// depend on it).
PhotometricFit AssessPhotometricFit(const PhotometricFitOptions& options,
                                    const GainFieldOptions* gains,
                                    const ElevationProblemData& data,
                                    const Image& elevation_rad,
                                    int num_threads = 1);

// The diagnosis verdict with the fit taken in: a frame the photometric
// model cannot explain (fit.poor) is "unexplained" instead of "effective"
// or "weak" (its elevation is not to be trusted however well the motion
// observes it); "degenerate" stays (a flat map then fits as well).
FrameVerdict VerdictWithFit(FrameVerdict verdict, const PhotometricFit& fit);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_PHOTOMETRIC_FIT_H_
