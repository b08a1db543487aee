#include "datasets/motion_sampler.h"

#include <cmath>
#include <sstream>

#include "solver/sonar_model.h"

namespace fls3d {

const std::array<const char*, 6>& MotionSpec::AxisNames() {
  static const std::array<const char*, 6> names = {
      "tx_m", "ty_m", "tz_m", "wx_deg", "wy_deg", "wz_deg"};
  return names;
}

bool MotionSpec::Check(std::string* error) const {
  std::ostringstream s;
  bool moving = false;
  for (int a = 0; a < 6; ++a) {
    const double lo = ranges[a][0], hi = ranges[a][1];
    const double limit = a < 3 ? 2.0 : 45.0;
    if (!(lo >= 0.0 && lo <= hi && hi <= limit)) {
      s << AxisNames()[a] << " = [" << lo << ", " << hi
        << "] must satisfy 0 <= lo <= hi <= " << limit;
      if (error != nullptr) *error = s.str();
      return false;
    }
    moving = moving || hi > 0.0;
  }
  if (!moving) {
    if (error != nullptr) *error = "no axis moves (every range is [0, 0])";
    return false;
  }
  if (combination != "all" && combination != "random_subset") {
    if (error != nullptr) {
      *error = "combination = \"" + combination +
               "\" must be \"all\" or \"random_subset\"";
    }
    return false;
  }
  return true;
}

Rigid3d SampleMotion(const MotionSpec& spec, Random* random) {
  std::array<bool, 6> active{};
  int count = 0;
  // Always draw the same number of values, so that one sample's draws do
  // not depend on which axes happen to be active.
  std::array<double, 6> coin{};
  for (int a = 0; a < 6; ++a) coin[a] = random->Uniform();
  for (int a = 0; a < 6; ++a) {
    active[a] =
        spec.ranges[a][1] > 0.0 && (spec.combination == "all" || coin[a] < 0.5);
    count += active[a];
  }
  if (count == 0) {  // random_subset drew nothing: take the first moving axis
    for (int a = 0; a < 6; ++a) {
      if (spec.ranges[a][1] > 0.0) {
        active[a] = true;
        break;
      }
    }
  }
  Eigen::Vector3d t = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  for (int a = 0; a < 6; ++a) {
    const double magnitude =
        random->Uniform(spec.ranges[a][0], spec.ranges[a][1]);
    const double value = random->Sign() * magnitude;
    if (!active[a]) continue;
    if (a < 3) {
      t[a] = value;
    } else {
      w[a - 3] = DegToRad(value);
    }
  }
  return RigidFromRotationVector(w, t);
}

}  // namespace fls3d
