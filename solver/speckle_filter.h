// Speckle smoothing for the finest pyramid level's data term. Speckle is
// multiplicative (I · G, G of unit mean with relative spread 1/√L for L
// looks, datasets/sensor_noise.h), independent between views, and at the
// finest level nothing averages it (the coarser levels' 2x2 blocks halve
// it), so the fine level fits elevation roughness to it. A small Gaussian
// smoothing of the target and sources, applied only where the images are
// measurably speckled, removes most of it; clean images keep their texture
// (the smoothing costs them accuracy, docs/photometric_model.md "Speckle").
#ifndef FLS3D_SOLVER_SPECKLE_FILTER_H_
#define FLS3D_SOLVER_SPECKLE_FILTER_H_

#include <vector>

#include "solver/elevation_problem.h"
#include "solver/image.h"
#include "solver/mask.h"

namespace fls3d {

// RelativeNoise's intensity floor for the solver: below it 8-bit
// quantization and the additive noise (σ 0.005 in the simulator) dominate
// the log steps.
constexpr double kSpeckleMinIntensity = 0.05;

// The image's relative noise: 1.4826 MAD / √2 of the log-intensity steps
// between neighbours along range, over pairs both in the mask and above
// `min_intensity` (dark pixels are quantization and additive noise). For
// fully developed speckle of L looks it is about 1/√L (0.25 for L = 16);
// texture adds to it (clean renders give 0.04-0.07). 0 without any pair.
double RelativeNoise(const Image& image, const Mask& mask,
                     double min_intensity);

// GaussianSmooth's kernel for `sigma_px` (> 0), its non-negative half: the
// weights of offsets 0..radius, radius = max(1, ceil(3σ)), normalized so
// that the taps -radius..radius sum to 1.
std::vector<double> GaussianHalfKernel(double sigma_px);

// `image` convolved with a normalized Gaussian of `sigma_px` (> 0) along
// both axes, the borders clamped (replicated).
void GaussianSmooth(double sigma_px, Image* image);

// `data` with the target and every source smoothed by GaussianSmooth.
ElevationProblemData SmoothedProblem(const ElevationProblemData& data,
                                     double sigma_px);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_SPECKLE_FILTER_H_
