// WarpCache's motion refinement: the warps rebuilt from the motion blocks and
// the pixels warped with motion_warp.h's seven-derivative Jet.

#include <utility>

#include "solver/motion_block.h"
#include "solver/motion_warp.h"
#include "solver/warp_cache.h"

namespace fls3d {

void WarpCache::EnableMotion(std::vector<const double*> motion_blocks) {
  motion_blocks_ = std::move(motion_blocks);
  motion_derivative_.assign(intensity_.size() * 6, 0.0);
  UpdateMotionWarps();
}

void WarpCache::UpdateMotionWarps() {
  const SonarModel& sonar = (*warps_)[0].sonar();
  motion_warps_.clear();
  for (const double* block : motion_blocks_) {
    motion_warps_.emplace_back(sonar, RigidFromBlock(block));
  }
}

void WarpCache::WarpPixelWithMotion(int k) {
  const Pixel& pixel = pixels_[k];
  for (int s = 0; s < num_sources_; ++s) {
    MotionJet value;
    MotionWarpAndSample(motion_warps_[s], *(*sources_)[s], pixel.row, pixel.col,
                        *pixel.elevation_rad, &value);
    double a, b;
    Compensation(pixel.row, s, &a, &b);
    const int slot = Slot(k, s);
    if (!slot_gain_.empty()) {  // the photometric model's gain field
      a *= slot_gain_[slot];
      b *= slot_gain_[slot];
    }
    raw_intensity_[slot] = value.a;
    intensity_[slot] = a * value.a + b;
    derivative_[slot] = a * value.v[0];
    for (int m = 0; m < 6; ++m) {
      motion_derivative_[static_cast<size_t>(slot) * 6 + m] =
          a * value.v[1 + m];
    }
  }
}

}  // namespace fls3d
