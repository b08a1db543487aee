#include "writers/diagnosis_outputs.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "io/atomic_file.h"
#include "io/motion_json.h"
#include "io/npy_file.h"
#include "io/pictures.h"

namespace fls3d {
namespace {

// JSON has no infinity: +inf (no information) is written as null.
nlohmann::ordered_json Number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

nlohmann::ordered_json Summary(const ElevationDiagnosis& d) {
  nlohmann::ordered_json j;
  j["degenerate"] = d.degenerate;
  j["verdict"] = ToString(d.verdict);
  j["observable_fraction"] = d.observable_fraction;
  j["num_pixels"] = d.num_pixels;
  j["num_solved_pixels"] = d.num_solved_pixels;
  j["effective_rank"] = d.effective_rank;
  j["median_sigma_data_rad"] = Number(d.median_sigma_data_rad);
  j["median_sigma_rad"] = Number(d.median_sigma_rad);
  j["residual_variance"] = d.residual_variance;
  j["num_residuals"] = d.num_residuals;
  j["residual_correlation"] = {d.residual_correlation[0],
                               d.residual_correlation[1]};
  j["noise_scale"] = d.noise_scale;
  j["score_inflation"] = d.score_inflation;
  j["posterior_temperature"] = d.posterior_temperature;
  return j;
}

nlohmann::ordered_json CalibrationJson(const SigmaCalibrationStats& c) {
  return {
      {"num_pixels", c.num_pixels},
      {"sigma_lo_rad", c.sigma_lo_rad},
      {"sigma_hi_rad", c.sigma_hi_rad},
      {"rms_sigma_rad", c.rms_sigma_rad},
      {"rms_error_rad", c.rms_error_rad},
      {"within_1_sigma", c.within_1_sigma},
      {"within_2_sigma", c.within_2_sigma},
      {"within_3_sigma", c.within_3_sigma},
      {"rms_z", c.rms_z},
      {"median_sigma_over_abs_error", Number(c.median_sigma_over_abs_error)}};
}

// The reliability diagram: per band of σ, log10 of its RMS error against
// log10 of its RMS σ (both as aperture fractions); calibrated = the
// diagonal.
Picture ReliabilityPicture(const SigmaCalibration& c, double aperture) {
  PlotSeries observed{"RMS error per sigma band", {}, {}, false};
  PlotSeries ideal{"calibrated (error = sigma)", {}, {}, true};
  for (const SigmaCalibrationStats& band : c.bands) {
    if (!(band.rms_sigma_rad > 0.0)) continue;
    const double x = std::log10(band.rms_sigma_rad / aperture);
    observed.x.push_back(x);
    observed.y.push_back(
        std::log10(std::max(band.rms_error_rad, 1e-6 * aperture) / aperture));
    ideal.x.push_back(x);
    ideal.y.push_back(x);
  }
  return LinePlot("reliability: " + std::to_string(c.num_pixels) + " pixels",
                  "log10 RMS sigma / aperture", "log10 RMS error / aperture",
                  {observed, ideal}, {});
}

// log10 of σ as a fraction of the aperture, for heat maps: -3 (1/1000 of
// the aperture) .. 0 (the whole aperture); +inf saturates at the top.
Image LogSigmaFraction(const Image& sigma, double aperture) {
  Image out(sigma.rows(), sigma.cols(), std::nanf(""));
  for (size_t p = 0; p < sigma.size(); ++p) {
    const double s = sigma.data()[p];
    if (std::isnan(s)) continue;
    out.data()[p] = static_cast<float>(
        std::isinf(s) ? 0.0 : std::min(0.0, std::log10(s / aperture)));
  }
  return out;
}

// The colour range of a log map: its 1st to 99th percentile, at least
// half a decade wide, within [-3, 0], so that σ's structure (a factor of
// two between textured and flat seabed) is not one colour on the full
// three-decade scale.
void LogRange(const Image& log_map, double* lo, double* hi) {
  std::vector<float> values;
  for (size_t p = 0; p < log_map.size(); ++p) {
    if (std::isfinite(log_map.data()[p])) values.push_back(log_map.data()[p]);
  }
  *lo = -3.0, *hi = 0.0;
  if (values.empty()) return;
  std::sort(values.begin(), values.end());
  *lo = std::max(-3.0, double(values[values.size() / 100]));
  *hi = std::min(0.0, double(values[values.size() - 1 - values.size() / 100]));
  if (*hi - *lo < 0.5) {
    const double mid = 0.5 * (*lo + *hi);
    *lo = std::max(-3.0, mid - 0.25);
    *hi = std::min(0.0, *lo + 0.5);
    *lo = *hi - 0.5;
  }
}

}  // namespace

std::string DiagnosisJson(const std::string& name,
                          const DiagnosisOptions& options,
                          const ElevationDiagnosis& diagnosis,
                          const DiagnosisContext& context) {
  nlohmann::ordered_json j;
  j["frame"] = name;
  // FORMAT.md's required fields first.
  j["degenerate"] = diagnosis.degenerate;
  j["observable_fraction"] = diagnosis.observable_fraction;
  j["num_pixels"] = diagnosis.num_pixels;
  j["thresholds"] = {
      {"observable_sigma_data_rad", diagnosis.sigma_threshold_rad},
      {"observable_sigma_fraction_of_aperture",
       options.observable_sigma_fraction},
      {"rank_sigma_data_rad", diagnosis.rank_threshold_rad},
      {"degenerate_below_observable_fraction", options.degenerate_below},
      {"effective_from_observable_fraction", options.effective_from}};
  j["verdict"] = ToString(diagnosis.verdict);
  j["options"] = {
      {"posterior", options.posterior},
      {"scale_discrepancy", options.scale_discrepancy},
      {"scale_discrepancy_iterations", options.scale_discrepancy_iterations}};
  j["at_solution"] = Summary(diagnosis);
  if (context.at_truth != nullptr) j["at_truth"] = Summary(*context.at_truth);
  if (context.calibration != nullptr) {
    const SigmaCalibration& c = *context.calibration;
    j["calibration"] = CalibrationJson(c);
    nlohmann::ordered_json bands = nlohmann::ordered_json::array();
    for (const SigmaCalibrationStats& band : c.bands) {
      bands.push_back(CalibrationJson(band));
    }
    j["calibration"]["bands"] = bands;
  }
  nlohmann::ordered_json motions = nlohmann::ordered_json::array();
  for (const MotionObservability& m : context.motions) {
    motions.push_back(
        {{"verdict", ToString(m.motion.verdict)},
         {"median_aperture_displacement_px", m.motion.median_px},
         {"dominant_component", TwistComponentName(m.dominant_component)}});
  }
  j["source_motions"] = motions;
  if (context.refined != nullptr) {
    j["refined_motions"] = RefinedMotionsJson(*context.refined);
    j["elevation_error_from_motion"] =
        MotionElevationErrorJson(*context.refined);
  }
  j["factor_nonzeros"] = diagnosis.factor_nonzeros;
  j["wall_time_s"] = diagnosis.total_seconds;
  j["timings_s"] = {{"evaluate", diagnosis.evaluate_seconds},
                    {"inversion", diagnosis.inversion_seconds},
                    {"scale_discrepancy", diagnosis.scale_discrepancy_seconds}};
  return j.dump(2) + "\n";
}

bool WriteDiagnosisOutputs(const std::string& folder, const std::string& name,
                           const SonarModel& sonar,
                           const DiagnosisOptions& options,
                           const ElevationDiagnosis& diagnosis,
                           const DiagnosisContext& context,
                           std::string* error) {
  const double aperture = 2.0 * sonar.max_elevation_rad();
  const Image log_data = LogSigmaFraction(diagnosis.sigma_data_rad, aperture);
  const Image log_post = LogSigmaFraction(diagnosis.sigma_rad, aperture);
  const int fan_width = 2 * sonar.cols() + 64;
  const std::string unit = "log10 s/a";  // σ / aperture
  double lo, hi;
  LogRange(log_post, &lo, &hi);
  const std::vector<Picture> pictures = {
      ColourPicture(log_data, -3.0, 0.0, unit),
      ColourPicture(log_post, lo, hi, unit),
      ColourPicture(FanView(sonar, log_data, fan_width), -3.0, 0.0, unit),
      ColourPicture(FanView(sonar, log_post, fan_width), lo, hi, unit)};
  const std::vector<std::string> titles = {"sigma_data", "sigma",
                                           "sigma_data (fan)", "sigma (fan)"};
  const std::string reliability_path =
      JoinPath(folder, name + ".reliability.png");
  const bool has_reliability =
      context.calibration != nullptr && !context.calibration->bands.empty();
  AtomicFileGroup group;  // all files of the frame, or none
  if (has_reliability &&
      !WritePicture(reliability_path,
                    ReliabilityPicture(*context.calibration, aperture),
                    error)) {
    return false;
  }
  const bool written =
      WriteNpyFloat32(JoinPath(folder, name + ".sigma.npy"),
                      diagnosis.sigma_rad, error) &&
      WriteNpyFloat32(JoinPath(folder, name + ".sigma_data.npy"),
                      diagnosis.sigma_data_rad, error) &&
      WritePicture(JoinPath(folder, name + ".diagnosis.png"),
                   Montage(pictures, titles), error) &&
      WriteFileAtomically(JoinPath(folder, name + ".diagnosis.json"),
                          DiagnosisJson(name, options, diagnosis, context),
                          error) &&
      group.Commit(error);
  // An earlier run's reliability diagram (with ground truth) does not
  // belong to this diagnosis.
  if (written && !has_reliability) {
    std::error_code ignored;
    std::filesystem::remove(reliability_path, ignored);
  }
  return written;
}

}  // namespace fls3d
