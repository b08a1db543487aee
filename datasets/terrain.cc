#include "datasets/terrain.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "util/check_error.h"
#include "util/thread_pool.h"

namespace fls3d {
namespace {

using check::Fail;
using check::Num;

}  // namespace

bool TerrainOptions::Check(std::string* error) const {
  if (noise != "hetero" && noise != "fbm" && noise != "flat") {
    return Fail(error, "noise = \"" + noise +
                           "\" must be \"hetero\", \"fbm\" or \"flat\"");
  }
  if (!(cell_m > 0.0) || !(cell_m <= 1.0)) {
    return Fail(error, "cell_m = " + Num(cell_m) + " must be in (0, 1]");
  }
  if (!(extent_m >= 10.0 * cell_m) || !(extent_m <= 200.0)) {
    return Fail(error, "extent_m = " + Num(extent_m) +
                           " must be in [10 * cell_m, 200]");
  }
  // 5000^2 nodes of float heights plus the double noise field: 300 MB.
  if (extent_m / cell_m > 5000.0) {
    return Fail(error, "extent_m / cell_m = " + Num(extent_m / cell_m) +
                           " must be <= 5000 (grid too large)");
  }
  if (!(feature_size_m > 0.0)) {
    return Fail(error,
                "feature_size_m = " + Num(feature_size_m) + " must be > 0");
  }
  if (!(relief_m >= 0.0) || !(relief_m <= 10.0)) {
    return Fail(error, "relief_m = " + Num(relief_m) + " must be in [0, 10]");
  }
  if (octaves.octaves < 1 || octaves.octaves > 16) {
    return Fail(error,
                "octaves = " + Num(octaves.octaves) + " must be in [1, 16]");
  }
  if (!(octaves.lacunarity > 1.0) || !(octaves.lacunarity <= 4.0)) {
    return Fail(error, "lacunarity = " + Num(octaves.lacunarity) +
                           " must be in (1, 4]");
  }
  if (!(octaves.gain > 0.0) || !(octaves.gain < 1.0)) {
    return Fail(error,
                "roughness = " + Num(octaves.gain) + " must be in (0, 1)");
  }
  if (!std::isfinite(octaves.offset) || std::abs(octaves.offset) > 10.0) {
    return Fail(error,
                "offset = " + Num(octaves.offset) + " must be in [-10, 10]");
  }
  return true;
}

Heightfield::Heightfield(int nodes_x, int nodes_y, double cell_m,
                         std::vector<float> heights)
    : nx_(nodes_x), ny_(nodes_y), cell_(cell_m), heights_(std::move(heights)) {
  CHECK_GE(nx_, 2);
  CHECK_GE(ny_, 2);
  CHECK_EQ(heights_.size(), static_cast<size_t>(nx_) * ny_);
  max_height_ = -1e300;
  double max_step = 0.0;
  for (int iy = 0; iy < ny_; ++iy) {
    for (int ix = 0; ix < nx_; ++ix) {
      const double h = node(ix, iy);
      max_height_ = std::max(max_height_, h);
      if (ix + 1 < nx_)
        max_step = std::max(max_step, std::abs(node(ix + 1, iy) - h));
      if (iy + 1 < ny_)
        max_step = std::max(max_step, std::abs(node(ix, iy + 1) - h));
    }
  }
  // Inside a bilinear cell each partial derivative is a convex combination
  // of two edge differences, so |grad h| <= sqrt(2) max|edge step| / cell.
  max_slope_ = std::sqrt(2.0) * max_step / cell_;
}

double Heightfield::Height(double x, double y) const {
  const double gx = std::min(std::max(x / cell_, 0.0), nx_ - 1.0);
  const double gy = std::min(std::max(y / cell_, 0.0), ny_ - 1.0);
  const int ix = std::min(static_cast<int>(gx), nx_ - 2);
  const int iy = std::min(static_cast<int>(gy), ny_ - 2);
  const double fx = gx - ix, fy = gy - iy;
  const size_t k = static_cast<size_t>(iy) * nx_ + ix;
  const double h00 = heights_[k], h10 = heights_[k + 1];
  const double h01 = heights_[k + nx_], h11 = heights_[k + nx_ + 1];
  const double a = h00 + fx * (h10 - h00);
  const double b = h01 + fx * (h11 - h01);
  return a + fy * (b - a);
}

Eigen::Vector2d Heightfield::NodeGradient(int ix, int iy) const {
  const int x0 = std::max(ix - 1, 0), x1 = std::min(ix + 1, nx_ - 1);
  const int y0 = std::max(iy - 1, 0), y1 = std::min(iy + 1, ny_ - 1);
  return Eigen::Vector2d((node(x1, iy) - node(x0, iy)) / ((x1 - x0) * cell_),
                         (node(ix, y1) - node(ix, y0)) / ((y1 - y0) * cell_));
}

Eigen::Vector3d Heightfield::Normal(double x, double y) const {
  const double gx = std::min(std::max(x / cell_, 0.0), nx_ - 1.0);
  const double gy = std::min(std::max(y / cell_, 0.0), ny_ - 1.0);
  const int ix = std::min(static_cast<int>(gx), nx_ - 2);
  const int iy = std::min(static_cast<int>(gy), ny_ - 2);
  const double fx = gx - ix, fy = gy - iy;
  const Eigen::Vector2d g = (1 - fy) * ((1 - fx) * NodeGradient(ix, iy) +
                                        fx * NodeGradient(ix + 1, iy)) +
                            fy * ((1 - fx) * NodeGradient(ix, iy + 1) +
                                  fx * NodeGradient(ix + 1, iy + 1));
  // Surface F = z + h(x, y) = 0 (z down); grad F = (h_x, h_y, 1) points into
  // the ground, so the water-side normal is its negative.
  return Eigen::Vector3d(-g.x(), -g.y(), -1.0).normalized();
}

Heightfield GenerateTerrain(const TerrainOptions& options, uint64_t seed,
                            int num_threads) {
  std::string error;
  CHECK(options.Check(&error)) << error;
  const int n =
      static_cast<int>(std::lround(options.extent_m / options.cell_m)) + 1;
  std::vector<float> heights(static_cast<size_t>(n) * n, 0.0f);
  if (options.noise == "flat" || options.relief_m == 0.0) {
    return Heightfield(n, n, options.cell_m, std::move(heights));
  }
  const bool hetero = options.noise == "hetero";
  const double scale = 1.0 / options.feature_size_m;
  std::vector<double> raw(heights.size());
  ParallelFor(n, num_threads, [&](int iy) {
    const double y = iy * options.cell_m * scale;
    for (int ix = 0; ix < n; ++ix) {
      const double x = ix * options.cell_m * scale;
      raw[static_cast<size_t>(iy) * n + ix] =
          hetero ? HeteroTerrain(x, y, options.octaves, seed)
                 : Fbm(x, y, options.octaves, seed);
    }
  });
  // Zero mean, RMS relief_m; summed in a fixed order (deterministic).
  double sum = 0.0, sum2 = 0.0;
  for (double v : raw) sum += v;
  const double mean = sum / raw.size();
  for (double v : raw) sum2 += (v - mean) * (v - mean);
  const double rms = std::sqrt(sum2 / raw.size());
  const double gain = rms > 0.0 ? options.relief_m / rms : 0.0;
  for (size_t k = 0; k < raw.size(); ++k) {
    heights[k] = static_cast<float>((raw[k] - mean) * gain);
  }
  return Heightfield(n, n, options.cell_m, std::move(heights));
}

}  // namespace fls3d
