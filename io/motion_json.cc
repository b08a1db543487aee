#include "io/motion_json.h"

namespace fls3d {
namespace {

// ω in degrees, t in metres: the units of the flags.
nlohmann::ordered_json Components(const MotionVector& xi) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (int k = 0; k < 6; ++k) j.push_back(k < 3 ? RadToDeg(xi[k]) : xi[k]);
  return j;
}

}  // namespace

nlohmann::ordered_json RefinedMotionsJson(const ElevationSolution& solution) {
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (size_t s = 0; s < solution.source_from_target.size(); ++s) {
    const Rigid3d& m = solution.source_from_target[s];
    nlohmann::ordered_json j;
    j["source"] = s == 0 ? "prev" : "next";
    j["source_from_target"] = {
        {"tx", m.translation.x()}, {"ty", m.translation.y()},
        {"tz", m.translation.z()}, {"qx", m.rotation.x()},
        {"qy", m.rotation.y()},    {"qz", m.rotation.z()},
        {"qw", m.rotation.w()}};
    j["components"] = {"wx_deg", "wy_deg", "wz_deg", "tx_m", "ty_m", "tz_m"};
    if (s < solution.motion_correction.size()) {
      j["correction"] = Components(solution.motion_correction[s]);
    }
    if (s < solution.motion_posterior.size()) {
      const SourceMotionPosterior& p = solution.motion_posterior[s];
      j["prior_sigma"] = Components(p.prior_sigma);
      j["posterior_sigma"] = Components(p.posterior_sigma);
      j["sigma_given_elevation"] = Components(p.sigma_given_elevation);
      nlohmann::ordered_json rho = nlohmann::ordered_json::array();
      nlohmann::ordered_json fixed = nlohmann::ordered_json::array();
      for (int k = 0; k < 6; ++k) {
        rho.push_back(p.correlation_with_elevation[k]);
        fixed.push_back(p.fixed_by_images[k]);
      }
      j["correlation_with_elevation"] = rho;
      j["fixed_by_images"] = fixed;
    }
    all.push_back(j);
  }
  return all;
}

nlohmann::ordered_json MotionElevationErrorJson(
    const ElevationSolution& solution) {
  const ElevationErrorFromMotion& e = solution.motion_elevation_error;
  nlohmann::ordered_json shares;
  for (int k = 0; k < 6; ++k) {
    shares[MotionComponentName(k)] = e.mean_abs_error_of_component_rad[k];
  }
  return {{"expected_mae_rad", e.mean_abs_error_rad},
          {"of_component_rad", shares},
          {"dominant_component", MotionComponentName(DominantComponent(e))}};
}

}  // namespace fls3d
