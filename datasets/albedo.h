// The seabed's reflectivity (backscatter strength μ in sonar_renderer.h), an
// albedo texture independent of the relief, at two scales: broad patches
// (sediment types) and fine grain (shell, gravel), so images carry texture as
// real seabeds do and the photometric warp has something to lock on to.
#ifndef FLS3D_DATASETS_ALBEDO_H_
#define FLS3D_DATASETS_ALBEDO_H_

#include <cstdint>
#include <string>

namespace fls3d {

struct AlbedoOptions {
  double mean = 0.6;              // mean reflectivity (unitless, 0..1)
  double patch_size_m = 1.0;      // wavelength of the broad patches [m]
  double patch_amplitude = 0.25;  // their amplitude (reflectivity units)
  double grain_size_m = 0.03;     // wavelength of the fine grain [m]
  double grain_amplitude = 0.25;  // its amplitude (reflectivity units)
  double min = 0.05;              // clamp [0..1]
  double max = 1.0;               // clamp [min..1]

  bool Check(std::string* error) const;
};

class AlbedoTexture {
 public:
  AlbedoTexture() = default;
  AlbedoTexture(const AlbedoOptions& options, uint64_t seed)
      : options_(options), seed_(seed) {}
  // Reflectivity at world (x, y) [m], in [min, max].
  double Reflectivity(double x, double y) const;

 private:
  AlbedoOptions options_;
  uint64_t seed_ = 0;
};

}  // namespace fls3d

#endif  // FLS3D_DATASETS_ALBEDO_H_
