// The procedural seabed: a heightfield sampled on a regular grid from fBm or
// hetero-terrain noise (Blender A.N.T. Landscape-like), with relief,
// roughness and feature size as parameters.
//
// World frame of the simulator: x, y horizontal, z DOWN (like NED), so that a
// sonar whose y axis points to starboard has its z = x × y axis pointing at
// the seabed (see sonar_renderer.h). The seabed surface is z = -height(x, y):
// height is positive UP, its mean over the grid is 0.
#ifndef FLS3D_DATASETS_TERRAIN_H_
#define FLS3D_DATASETS_TERRAIN_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "datasets/noise.h"

namespace fls3d {

struct TerrainOptions {
  // "hetero" (Musgrave hetero terrain, A.N.T.'s default for the paper's
  // scenes), "fbm", or "flat" (height 0 everywhere, for tests).
  std::string noise = "hetero";
  double extent_m = 24.0;       // side of the square terrain [m], from (0, 0)
  double cell_m = 0.01;         // grid spacing [m]
  double feature_size_m = 2.0;  // wavelength of the first octave [m]
  double relief_m = 0.05;       // RMS height over the grid [m]
  OctaveOptions octaves;        // octaves, lacunarity, gain (roughness), offset

  bool Check(std::string* error) const;
};

// A heightfield on a regular grid, bilinearly interpolated; outside the grid
// the border heights continue.
class Heightfield {
 public:
  Heightfield() = default;
  Heightfield(int nodes_x, int nodes_y, double cell_m,
              std::vector<float> heights);

  int nodes_x() const { return nx_; }
  int nodes_y() const { return ny_; }
  double cell_m() const { return cell_; }
  double extent_x_m() const { return (nx_ - 1) * cell_; }
  double extent_y_m() const { return (ny_ - 1) * cell_; }
  double max_height_m() const { return max_height_; }
  // Upper bound on |grad height| of the bilinear surface (unitless).
  double max_slope() const { return max_slope_; }
  float node(int ix, int iy) const {
    return heights_[static_cast<size_t>(iy) * nx_ + ix];
  }

  // Height [m, positive up] at world (x, y) [m].
  double Height(double x, double y) const;
  // Unit surface normal pointing into the water (world z down, so its z is
  // negative): bilinear interpolation of central-difference node normals, so
  // that shading is smooth across grid cells.
  Eigen::Vector3d Normal(double x, double y) const;

 private:
  Eigen::Vector2d NodeGradient(int ix, int iy) const;

  int nx_ = 0;
  int ny_ = 0;
  double cell_ = 1.0;
  std::vector<float> heights_;
  double max_height_ = 0.0;
  double max_slope_ = 0.0;
};

// Samples the terrain of `options` with noise seed `seed`, heights shifted to
// zero mean and scaled to RMS relief_m. Uses `num_threads` threads (0 = all
// cores); the result does not depend on the thread count.
Heightfield GenerateTerrain(const TerrainOptions& options, uint64_t seed,
                            int num_threads = 0);

}  // namespace fls3d

#endif  // FLS3D_DATASETS_TERRAIN_H_
