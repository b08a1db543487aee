#include "writers/motion_verdict.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/atomic_file.h"
#include "io/pictures.h"

namespace fls3d {
namespace {

nlohmann::ordered_json SummaryJson(const SensitivitySummary& s) {
  nlohmann::ordered_json j;
  j["verdict"] = ToString(s.verdict);
  j["aperture_displacement_px"] = {{"median", s.median_px},
                                   {"p10", s.p10_px},
                                   {"p90", s.p90_px},
                                   {"max", s.max_px},
                                   {"median_range_bins", s.median_range_px},
                                   {"median_beams", s.median_beam_px}};
  j["local_sensitivity_px"] = {{"median", s.local_median_px},
                               {"p90", s.local_p90_px},
                               {"max", s.local_max_px}};
  return j;
}

std::string SummaryLine(const char* name, const SensitivitySummary& s) {
  char line[200];
  std::snprintf(line, sizeof(line),
                "  %-6s %-10s D median %7.3f px (p10 %7.3f, p90 %7.3f, max "
                "%7.3f; range bins %7.3f, beams %7.3f)\n",
                name, ToString(s.verdict), s.median_px, s.p10_px, s.p90_px,
                s.max_px, s.median_range_px, s.median_beam_px);
  return line;
}

}  // namespace

std::string MotionVerdictJson(const SonarModel& sonar, const Twist& twist,
                              const MotionObservabilityOptions& options,
                              const MotionObservability& result) {
  nlohmann::ordered_json j;
  j["verdict"] = ToString(result.motion.verdict);
  j["dominant_component"] = TwistComponentName(result.dominant_component);
  j["motion"] = {{"tx_m", twist.translation_m.x()},
                 {"ty_m", twist.translation_m.y()},
                 {"tz_m", twist.translation_m.z()},
                 {"wx_deg", RadToDeg(twist.rotation_rad.x())},
                 {"wy_deg", RadToDeg(twist.rotation_rad.y())},
                 {"wz_deg", RadToDeg(twist.rotation_rad.z())}};
  j["sonar"] = {
      {"range_resolution_m", sonar.range_resolution_m()},
      {"mean_beam_spacing_deg", RadToDeg(sonar.mean_beam_spacing_rad())},
      {"elevation_aperture_deg", RadToDeg(result.aperture_rad)}};
  j["thresholds_px"] = {
      {"degenerate_p90_below", options.degenerate_p90_below_px},
      {"effective_p10_from", options.effective_p10_from_px}};
  j["samples"] = {{"range", options.range_samples},
                  {"azimuth", options.azimuth_samples},
                  {"elevation", options.elevation_samples}};
  const nlohmann::ordered_json motion = SummaryJson(result.motion);
  for (auto it = motion.begin(); it != motion.end(); ++it) {
    if (it.key() != "verdict") j[it.key()] = it.value();
  }
  nlohmann::ordered_json components;
  for (int c = 0; c < kNumTwistComponents; ++c) {
    components[TwistComponentName(c)] = SummaryJson(result.components[c]);
  }
  j["components"] = components;
  return j.dump(2) + "\n";
}

std::string MotionVerdictReport(const MotionObservabilityOptions& options,
                                const MotionObservability& result) {
  std::ostringstream s;
  s << "verdict: " << ToString(result.motion.verdict) << " (dominant component "
    << TwistComponentName(result.dominant_component) << ")\n";
  s << "D = displacement an elevation change across the "
    << RadToDeg(result.aperture_rad)
    << " deg aperture causes; degenerate if p90 < "
    << options.degenerate_p90_below_px
    << " px, effective if p10 >= " << options.effective_p10_from_px << " px\n";
  s << SummaryLine("motion", result.motion);
  for (int c = 0; c < kNumTwistComponents; ++c) {
    s << SummaryLine(TwistComponentName(c), result.components[c]);
  }
  return s.str();
}

bool WriteMotionVerdict(const std::string& folder, const SonarModel& sonar,
                        const Twist& twist,
                        const MotionObservabilityOptions& options,
                        const MotionObservability& result, std::string* error) {
  const Image map =
      ApertureDisplacementMap(sonar, twist, options.elevation_samples);
  const double top = std::max(options.effective_p10_from_px,
                              static_cast<double>(*std::max_element(
                                  map.values().begin(), map.values().end())));
  const int fan_width = 2 * sonar.cols() + 64;
  const Picture picture =
      Montage({ColourPicture(map, 0.0, top, "px"),
               ColourPicture(FanView(sonar, map, fan_width), 0.0, top, "px")},
              {"D [px] (polar)", "D [px] (fan)"});
  AtomicFileGroup group;  // both files, or none
  return WritePicture(JoinPath(folder, "motion_sensitivity.png"), picture,
                      error) &&
         WriteFileAtomically(JoinPath(folder, "verdict.json"),
                             MotionVerdictJson(sonar, twist, options, result),
                             error) &&
         group.Commit(error);
}

}  // namespace fls3d
