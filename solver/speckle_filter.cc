#include "solver/speckle_filter.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "util/statistics.h"

namespace fls3d {
namespace {

// Half of a normalized Gaussian kernel: weights for offsets 0..3σ.
std::vector<double> HalfKernel(double sigma_px) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma_px)));
  std::vector<double> kernel(radius + 1);
  double total = 0.0;
  for (int k = 0; k <= radius; ++k) {
    kernel[k] = std::exp(-0.5 * k * k / (sigma_px * sigma_px));
    total += k == 0 ? kernel[k] : 2.0 * kernel[k];
  }
  for (double& weight : kernel) weight /= total;
  return kernel;
}

// One separable pass: along rows (a column's pixels) or along columns.
// Each output pixel sums its taps in the order k = -radius..radius, as a
// plain loop over k would; the loops run over whole lines of pixels per
// tap so that they vectorize (σ = 8 px has 49 taps).
void SmoothAxis(const std::vector<double>& kernel, bool along_rows,
                Image* image) {
  const Image input = *image;
  const int rows = input.rows(), cols = input.cols();
  const int radius = static_cast<int>(kernel.size()) - 1;
  std::vector<double> sum(cols);
  if (along_rows) {
    for (int r = 0; r < rows; ++r) {
      std::fill(sum.begin(), sum.end(), 0.0);
      for (int k = -radius; k <= radius; ++k) {
        const double weight = kernel[std::abs(k)];
        const float* line =
            input.data() +
            static_cast<size_t>(std::clamp(r + k, 0, rows - 1)) * cols;
        for (int c = 0; c < cols; ++c) sum[c] += weight * line[c];
      }
      float* out = image->data() + static_cast<size_t>(r) * cols;
      for (int c = 0; c < cols; ++c) out[c] = static_cast<float>(sum[c]);
    }
    return;
  }
  // Along columns: each row padded by its edge values.
  std::vector<double> padded(cols + 2 * radius);
  for (int r = 0; r < rows; ++r) {
    const float* line = input.data() + static_cast<size_t>(r) * cols;
    for (int c = -radius; c < cols + radius; ++c) {
      padded[c + radius] = line[std::clamp(c, 0, cols - 1)];
    }
    std::fill(sum.begin(), sum.end(), 0.0);
    for (int k = -radius; k <= radius; ++k) {
      const double weight = kernel[std::abs(k)];
      const double* tap = padded.data() + radius + k;
      for (int c = 0; c < cols; ++c) sum[c] += weight * tap[c];
    }
    float* out = image->data() + static_cast<size_t>(r) * cols;
    for (int c = 0; c < cols; ++c) out[c] = static_cast<float>(sum[c]);
  }
}

}  // namespace

double RelativeNoise(const Image& image, const Mask& mask,
                     double min_intensity) {
  std::vector<double> steps;
  if (mask.size() != image.size()) return 0.0;  // Check()ed data never
  const size_t cols = image.cols();
  for (size_t p = 0; p + cols < image.size(); ++p) {
    const size_t q = p + cols;  // the next range row
    if (!mask[p] || !mask[q]) continue;
    const double a = image.data()[p], b = image.data()[q];
    if (a <= min_intensity || b <= min_intensity) continue;
    steps.push_back(std::log(a / b));
  }
  if (steps.empty()) return 0.0;
  const double centre = Median(&steps);
  for (double& step : steps) step = std::abs(step - centre);
  return kMadToSigma * Median(&steps) / std::sqrt(2.0);
}

void GaussianSmooth(double sigma_px, Image* image) {
  const std::vector<double> kernel = HalfKernel(sigma_px);
  SmoothAxis(kernel, true, image);
  SmoothAxis(kernel, false, image);
}

ElevationProblemData SmoothedProblem(const ElevationProblemData& data,
                                     double sigma_px) {
  ElevationProblemData smoothed = data;
  GaussianSmooth(sigma_px, &smoothed.target);
  for (ElevationSource& source : smoothed.sources) {
    GaussianSmooth(sigma_px, &source.image);
  }
  return smoothed;
}

}  // namespace fls3d
