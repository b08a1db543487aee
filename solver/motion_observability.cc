#include "solver/motion_observability.h"

#include <ceres/jet.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "solver/enum_names.h"
#include "util/check_error.h"

namespace fls3d {
namespace {

using check::Fail;
using check::Num;

// Percentile q in [0, 1] of ascending `sorted` values, interpolating
// linearly between order statistics.
double Percentile(const std::vector<double>& sorted, double q) {
  CHECK(!sorted.empty());
  const double at = q * (sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (at - lo) * (sorted[hi] - sorted[lo]);
}

// dθ/dcol [rad per column] at `azimuth_rad`: the local beam spacing.
double BeamSpacingAt(const SonarModel& sonar, double azimuth_rad) {
  using Jet = ceres::Jet<double, 1>;
  const double col = sonar.ColOfAzimuth(azimuth_rad);
  return sonar.AzimuthOfCol(Jet(col, 0)).v[0];
}

// ElevationSensitivityPx with the local beam spacing [rad] given.
Eigen::Vector2d SensitivityPx(const SonarModel& sonar, const Twist& twist,
                              double range_m, double azimuth_rad,
                              double beam_spacing_rad, double elevation_rad) {
  const Eigen::Vector2d d_xy = MotionFieldElevationSensitivity(
      range_m, azimuth_rad, elevation_rad, twist);
  const double c = std::cos(azimuth_rad), s = std::sin(azimuth_rad);
  const double radial_m = c * d_xy.x() + s * d_xy.y();
  const double tangential_m = -s * d_xy.x() + c * d_xy.y();
  return Eigen::Vector2d(radial_m / sonar.range_resolution_m(),
                         tangential_m / (range_m * beam_spacing_rad));
}

// The elevation of the midpoint of slice k of n over the aperture.
double ElevationSample(const SonarModel& sonar, int k, int n) {
  const double bound = sonar.max_elevation_rad();
  return -bound + (k + 0.5) * (2.0 * bound / n);
}

struct FanSample {
  double range_m;
  double azimuth_rad;
  double beam_spacing_rad;
};

std::vector<FanSample> FanSamples(const SonarModel& sonar,
                                  const MotionObservabilityOptions& options) {
  std::vector<FanSample> samples;
  samples.reserve(static_cast<size_t>(options.range_samples) *
                  options.azimuth_samples);
  for (int i = 0; i < options.range_samples; ++i) {
    const double row = (i + 0.5) * sonar.rows() / options.range_samples - 0.5;
    for (int j = 0; j < options.azimuth_samples; ++j) {
      const double col =
          (j + 0.5) * sonar.cols() / options.azimuth_samples - 0.5;
      const double azimuth_rad = sonar.AzimuthOfCol(col);
      samples.push_back({sonar.RangeOfRow(row), azimuth_rad,
                         BeamSpacingAt(sonar, azimuth_rad)});
    }
  }
  return samples;
}

SensitivitySummary Summarize(const SonarModel& sonar, const Twist& twist,
                             const std::vector<FanSample>& fan,
                             const MotionObservabilityOptions& options) {
  const int n = options.elevation_samples;
  const double aperture = 2.0 * sonar.max_elevation_rad();
  std::vector<double> total, range_part, beam_part, local;
  total.reserve(fan.size());
  range_part.reserve(fan.size());
  beam_part.reserve(fan.size());
  local.reserve(fan.size() * n);
  for (const FanSample& s : fan) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector2d d =
          SensitivityPx(sonar, twist, s.range_m, s.azimuth_rad,
                        s.beam_spacing_rad, ElevationSample(sonar, k, n));
      sum += d;
      local.push_back(d.norm() * aperture);
    }
    const Eigen::Vector2d net = sum / n * aperture;
    total.push_back(net.norm());
    range_part.push_back(std::abs(net.x()));
    beam_part.push_back(std::abs(net.y()));
  }
  for (std::vector<double>* v : {&total, &range_part, &beam_part, &local}) {
    std::sort(v->begin(), v->end());
  }
  SensitivitySummary summary;
  summary.median_px = Percentile(total, 0.5);
  summary.p10_px = Percentile(total, 0.1);
  summary.p90_px = Percentile(total, 0.9);
  summary.max_px = total.back();
  summary.median_range_px = Percentile(range_part, 0.5);
  summary.median_beam_px = Percentile(beam_part, 0.5);
  summary.local_median_px = Percentile(local, 0.5);
  summary.local_p90_px = Percentile(local, 0.9);
  summary.local_max_px = local.back();
  summary.verdict =
      VerdictOfDisplacement(summary.p10_px, summary.p90_px, options);
  return summary;
}

}  // namespace

namespace {

constexpr EnumNames<MotionVerdict, 3> kVerdictNames = {{
    {MotionVerdict::kDegenerate, "degenerate"},
    {MotionVerdict::kWeak, "weak"},
    {MotionVerdict::kEffective, "effective"},
}};

}  // namespace

const char* ToString(MotionVerdict verdict) {
  return NameOf(kVerdictNames, verdict);
}

bool MotionVerdictFromString(const std::string& name, MotionVerdict* verdict,
                             std::string* error) {
  return ValueOf(kVerdictNames, "verdict", name, verdict, error);
}

const char* TwistComponentName(int component) {
  static const char* const kNames[kNumTwistComponents] = {"tx", "ty", "tz",
                                                          "wx", "wy", "wz"};
  if (component < 0 || component >= kNumTwistComponents) return "none";
  return kNames[component];
}

Twist TwistComponent(const Twist& twist, int component) {
  CHECK(component >= 0 && component < kNumTwistComponents) << component;
  Twist only;
  if (component < 3) {
    only.translation_m(component) = twist.translation_m(component);
  } else {
    only.rotation_rad(component - 3) = twist.rotation_rad(component - 3);
  }
  return only;
}

bool MotionObservabilityOptions::Check(std::string* error) const {
  if (range_samples < 1) {
    return Fail(error,
                "range_samples = " + Num(range_samples) + " must be >= 1");
  }
  if (azimuth_samples < 1) {
    return Fail(error,
                "azimuth_samples = " + Num(azimuth_samples) + " must be >= 1");
  }
  if (elevation_samples < 2) {
    return Fail(error, "elevation_samples = " + Num(elevation_samples) +
                           " must be >= 2");
  }
  if (!(degenerate_p90_below_px > 0.0) ||
      !std::isfinite(degenerate_p90_below_px)) {
    return Fail(error, "degenerate_p90_below_px = " +
                           Num(degenerate_p90_below_px) + " must be > 0");
  }
  if (!(effective_p10_from_px > degenerate_p90_below_px) ||
      !std::isfinite(effective_p10_from_px)) {
    return Fail(error, "effective_p10_from_px = " + Num(effective_p10_from_px) +
                           " must be > degenerate_p90_below_px = " +
                           Num(degenerate_p90_below_px));
  }
  return true;
}

Eigen::Vector2d ElevationSensitivityPx(const SonarModel& sonar,
                                       const Twist& twist, double range_m,
                                       double azimuth_rad,
                                       double elevation_rad) {
  return SensitivityPx(sonar, twist, range_m, azimuth_rad,
                       BeamSpacingAt(sonar, azimuth_rad), elevation_rad);
}

Eigen::Vector2d ApertureDisplacementPx(const SonarModel& sonar,
                                       const Twist& twist, double range_m,
                                       double azimuth_rad,
                                       int elevation_samples) {
  CHECK_GE(elevation_samples, 1);
  const double spacing_rad = BeamSpacingAt(sonar, azimuth_rad);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k = 0; k < elevation_samples; ++k) {
    sum += SensitivityPx(sonar, twist, range_m, azimuth_rad, spacing_rad,
                         ElevationSample(sonar, k, elevation_samples));
  }
  return sum / elevation_samples * (2.0 * sonar.max_elevation_rad());
}

MotionVerdict VerdictOfDisplacement(double p10_px, double p90_px,
                                    const MotionObservabilityOptions& options) {
  if (p90_px < options.degenerate_p90_below_px) {
    return MotionVerdict::kDegenerate;
  }
  if (p10_px >= options.effective_p10_from_px) {
    return MotionVerdict::kEffective;
  }
  return MotionVerdict::kWeak;
}

bool AnalyzeMotionObservability(const SonarModel& sonar, const Twist& twist,
                                const MotionObservabilityOptions& options,
                                MotionObservability* result,
                                std::string* error) {
  CHECK(result != nullptr);
  if (!options.Check(error)) return false;
  if (!twist.translation_m.allFinite() || !twist.rotation_rad.allFinite()) {
    return Fail(error, "the motion (twist) has a non-finite component");
  }
  *result = MotionObservability();
  result->aperture_rad = 2.0 * sonar.max_elevation_rad();
  const std::vector<FanSample> fan = FanSamples(sonar, options);
  result->motion = Summarize(sonar, twist, fan, options);
  double best = -1.0;
  for (int c = 0; c < kNumTwistComponents; ++c) {
    result->components[c] =
        Summarize(sonar, TwistComponent(twist, c), fan, options);
    const SensitivitySummary& s = result->components[c];
    if (s.verdict != MotionVerdict::kDegenerate && s.median_px > best) {
      best = s.median_px;
      result->dominant_component = c;
    }
  }
  return true;
}

Image ApertureDisplacementMap(const SonarModel& sonar, const Twist& twist,
                              int elevation_samples) {
  Image map(sonar.rows(), sonar.cols());
  for (int row = 0; row < sonar.rows(); ++row) {
    const double range_m = sonar.RangeOfRow(static_cast<double>(row));
    for (int col = 0; col < sonar.cols(); ++col) {
      map(row, col) = static_cast<float>(
          ApertureDisplacementPx(sonar, twist, range_m,
                                 sonar.beam_azimuths_rad()[col],
                                 elevation_samples)
              .norm());
    }
  }
  return map;
}

std::vector<MotionObservability> AnalyzeSourceMotions(
    const ElevationProblemData& problem) {
  std::vector<MotionObservability> motions;
  for (const ElevationSource& source : problem.sources) {
    MotionObservability m;
    std::string ignored;
    if (AnalyzeMotionObservability(
            *problem.sonar,
            TwistFromSourceFromTarget(source.source_from_target),
            MotionObservabilityOptions(), &m, &ignored)) {
      motions.push_back(m);
    }
  }
  return motions;
}

}  // namespace fls3d
