// The noise of a frame's photometric residuals, measured at an elevation map
// (a solution): the likelihood the posterior σ of elevation_diagnosis.h
// rests on, taken from the data rather than assumed.
//
// For each solved pixel p and each source s that sees it (at φ̂_p),
//   e_s(p) = I_t(p) − Ĩ_s(p; φ̂_p),   g_s(p) = dĨ_s/dφ at φ̂_p
// (the WarpCache's values, compensated when the solver compensates).
//   - scale[s] = 1.4826 × MAD of e_s: the σ of the residuals' Gaussian core.
//     Shadows, occlusions and objects the model gets wrong make the heavy
//     tail; a mean of squares would spread their misfit over every pixel
//     (the old s² did, and σ was then ~15 times the error on good frames).
//   - correlation[axis]: the correlation of neighbouring standardized
//     residuals e_s / scale[s], clipped at ±3 so the tail does not decide
//     it, along rows (axis 0) and columns (axis 1), over neighbour pairs
//     both seen by s, pooled over the sources.
//   - l1_variance_factor[s] = 1 / (4 f(0)²), f the density of e_s / scale
//     at its median (from the share within ±1/2): the solver's data term is
//     an L1, whose estimate has the variance of a median, 1 / (4 f(0)²)
//     per observation, not the Gaussian MLE's 1 (π / 2 for Gaussian noise;
//     speckle's heavier core changes it).
//   - information[v] = Σ_s g_s(p)² / (l1_variance_factor[s] scale[s]²)
//     [1/rad²]: the information of unknown v's elevation; 0
//     where no source sees the pixel or the warped source is flat there
//     (shadows, featureless seabed), which is where the data cannot tell.
//   - score_inflation[k] for blocks of B = 2^k x 2^k pixels: Σ_blocks
//     (Σ_p u_p)² / Σ_blocks Σ_p u_p² of u_p = Σ_s z_s(p), the standardized
//     clipped residuals, over blocks at least half solved. Pooling B²
//     pixels' information (what the smoothness does) shrinks the variance
//     B² times when their errors are independent (F = 1) and not at all
//     when fully correlated (F = B²): F is the pooled variance's
//     inflation, measured at every scale (texture, resolution cell, the
//     smooth model error of a view change). Residuals, not the scores
//     g_s z_s: at a solution the fit has cancelled the pooled scores (their
//     F came out below 1 there while it was 2.5 at the truth, 512x128 ω_x).
#ifndef FLS3D_SOLVER_RESIDUAL_NOISE_H_
#define FLS3D_SOLVER_RESIDUAL_NOISE_H_

#include <vector>

#include "solver/elevation_problem.h"
#include "solver/unknown_index.h"
#include "solver/warp_cache.h"

namespace fls3d {

struct ResidualNoise {
  std::vector<double> scale;               // per source [intensity]; 0: unseen
  std::vector<int> num_seen;               // per source: pixels it sees
  std::vector<double> l1_variance_factor;  // per source
  double correlation[2] = {0.0, 0.0};
  std::vector<double> information;      // per unknown [1/rad²]
  std::vector<double> score_inflation;  // F for B = 1, 2, 4, ..., 32
};

// F for pooling `num_pooled` >= 1 pixels (B = √num_pooled): log F
// interpolated linearly in log B, extrapolated with the last slope beyond
// the largest block, and kept in [1, B²].
double PoolingInflation(const ResidualNoise& noise, double num_pooled);

// `index` maps image pixels to unknowns, `phi` holds the unknowns [rad]
// and `cache` their current warps (Update()d).
void MeasureResidualNoise(const ElevationProblemData& data,
                          const UnknownIndex& index,
                          const std::vector<double>& phi,
                          const WarpCache& cache, ResidualNoise* noise);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_RESIDUAL_NOISE_H_
