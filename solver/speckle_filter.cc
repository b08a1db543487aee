#include "solver/speckle_filter.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "util/statistics.h"

namespace fls3d {
namespace {

// How many output pixels of a line one pass sums at a time: their partial
// sums stay in registers across all taps instead of being loaded and
// stored once per tap (16 doubles are eight SSE2 registers).
constexpr int kSmoothBlock = 16;

// Output pixels [c0, c0 + count) of one line: tap k reads lines[k + radius]
// (each padded to whole blocks), summed in the order k = -radius..radius as
// a plain loop over k would.
void SmoothBlock(const std::vector<double>& kernel,
                 const std::vector<const double*>& lines, int c0, int count,
                 float* out) {
  const int radius = static_cast<int>(kernel.size()) - 1;
  double sum[kSmoothBlock] = {};
  for (int k = -radius; k <= radius; ++k) {
    const double weight = kernel[std::abs(k)];
    const double* line = lines[k + radius] + c0;
    for (int b = 0; b < kSmoothBlock; ++b) sum[b] += weight * line[b];
  }
  for (int b = 0; b < count; ++b) out[c0 + b] = static_cast<float>(sum[b]);
}

// One output line from its taps' lines, block by block.
void SmoothLine(const std::vector<double>& kernel,
                const std::vector<const double*>& lines, int cols, float* out) {
  for (int c0 = 0; c0 < cols; c0 += kSmoothBlock) {
    SmoothBlock(kernel, lines, c0, std::min(kSmoothBlock, cols - c0), out);
  }
}

// One separable pass: along rows (a column's pixels) or along columns. The
// input is read as doubles once, in lines padded to whole blocks (σ = 8 px
// has 49 taps, each of which read every pixel as a float before).
void SmoothAxis(const std::vector<double>& kernel, bool along_rows,
                Image* image) {
  const int rows = image->rows(), cols = image->cols();
  const int radius = static_cast<int>(kernel.size()) - 1;
  const int padded_cols =
      (cols + kSmoothBlock - 1) / kSmoothBlock * kSmoothBlock;
  std::vector<const double*> lines(2 * radius + 1);
  if (along_rows) {
    std::vector<double> input(static_cast<size_t>(rows) * padded_cols, 0.0);
    for (int r = 0; r < rows; ++r) {
      std::copy_n(image->data() + static_cast<size_t>(r) * cols, cols,
                  input.data() + static_cast<size_t>(r) * padded_cols);
    }
    for (int r = 0; r < rows; ++r) {
      for (int k = -radius; k <= radius; ++k) {
        lines[k + radius] =
            input.data() +
            static_cast<size_t>(std::clamp(r + k, 0, rows - 1)) * padded_cols;
      }
      SmoothLine(kernel, lines, cols,
                 image->data() + static_cast<size_t>(r) * cols);
    }
    return;
  }
  // Along columns: each row padded by its edge values; tap k reads it
  // shifted by k.
  std::vector<double> padded(padded_cols + 2 * radius);
  for (int k = -radius; k <= radius; ++k) {
    lines[k + radius] = padded.data() + radius + k;
  }
  for (int r = 0; r < rows; ++r) {
    float* line = image->data() + static_cast<size_t>(r) * cols;
    for (int c = -radius; c < padded_cols + radius; ++c) {
      padded[c + radius] = line[std::clamp(c, 0, cols - 1)];
    }
    SmoothLine(kernel, lines, cols, line);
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

std::vector<double> GaussianHalfKernel(double sigma_px) {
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

void GaussianSmooth(double sigma_px, Image* image) {
  const std::vector<double> kernel = GaussianHalfKernel(sigma_px);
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
