// Random sonar motions for dataset triplets (the paper's Table I).
//
// A motion sample δ is the sonar's motion from the target pose to a source
// pose, expressed in the TARGET sonar frame:
//   world_from_source = world_from_target * δ,
// so the warp's source_from_target (FORMAT.md) is δ⁻¹. δ's translation
// (tx, ty, tz) [m] and rotation vector (ωx, ωy, ωz) [rad] are drawn per axis:
// magnitude uniform in [lo, hi], sign +/- with equal probability.
#ifndef FLS3D_DATASETS_MOTION_SAMPLER_H_
#define FLS3D_DATASETS_MOTION_SAMPLER_H_

#include <array>
#include <string>

#include "datasets/random.h"
#include "solver/rigid_motion.h"

namespace fls3d {

struct MotionSpec {
  // Magnitude ranges [lo, hi] per axis, in the order tx, ty, tz [m],
  // wx, wy, wz [deg]; an axis with hi == 0 does not move.
  std::array<std::array<double, 2>, 6> ranges{};
  // "all": every moving axis moves in each sample (a basic motion when one
  // axis moves). "random_subset": each moving axis moves with probability
  // 1/2, at least one per sample (the mixed-motion recipe).
  std::string combination = "all";

  static const std::array<const char*, 6>&
  AxisNames();  // "tx_m", ..., "wz_deg"
  bool Check(std::string* error) const;
};

// One sample δ = target_from_source-frame motion (see above).
Rigid3d SampleMotion(const MotionSpec& spec, Random* random);

}  // namespace fls3d

#endif  // FLS3D_DATASETS_MOTION_SAMPLER_H_
