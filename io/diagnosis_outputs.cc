#include "io/diagnosis_outputs.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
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
  j["verdict"] = d.verdict;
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
  return j;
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

}  // namespace

SigmaCalibration CalibrateSigma(const Image& estimate, const Image& truth,
                                const Image& sigma) {
  SigmaCalibration c;
  int within[3] = {0, 0, 0};
  for (size_t p = 0; p < truth.size(); ++p) {
    const double e = estimate.data()[p], t = truth.data()[p],
                 s = sigma.data()[p];
    if (!std::isfinite(e) || !std::isfinite(t) || !std::isfinite(s)) continue;
    ++c.num_pixels;
    const double err = std::abs(e - t);
    for (int k = 0; k < 3; ++k) within[k] += err <= (k + 1) * s;
  }
  if (c.num_pixels > 0) {
    c.within_1_sigma = double(within[0]) / c.num_pixels;
    c.within_2_sigma = double(within[1]) / c.num_pixels;
    c.within_3_sigma = double(within[2]) / c.num_pixels;
  }
  return c;
}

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
  j["verdict"] = diagnosis.verdict;
  j["at_solution"] = Summary(diagnosis);
  if (context.at_truth != nullptr) j["at_truth"] = Summary(*context.at_truth);
  if (context.calibration != nullptr) {
    const SigmaCalibration& c = *context.calibration;
    j["calibration"] = {{"num_pixels", c.num_pixels},
                        {"within_1_sigma", c.within_1_sigma},
                        {"within_2_sigma", c.within_2_sigma},
                        {"within_3_sigma", c.within_3_sigma}};
  }
  nlohmann::ordered_json motions = nlohmann::ordered_json::array();
  for (const MotionObservability& m : context.motions) {
    motions.push_back(
        {{"verdict", MotionVerdictName(m.motion.verdict)},
         {"median_aperture_displacement_px", m.motion.median_px},
         {"dominant_component", TwistComponentName(m.dominant_component)}});
  }
  j["source_motions"] = motions;
  j["factor_nonzeros"] = diagnosis.factor_nonzeros;
  j["wall_time_s"] = diagnosis.total_seconds;
  j["timings_s"] = {{"evaluate", diagnosis.evaluate_seconds},
                    {"inversion", diagnosis.inversion_seconds}};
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
  const std::vector<Picture> pictures = {
      ColourPicture(log_data, -3.0, 0.0, unit),
      ColourPicture(log_post, -3.0, 0.0, unit),
      ColourPicture(FanView(sonar, log_data, fan_width), -3.0, 0.0, unit),
      ColourPicture(FanView(sonar, log_post, fan_width), -3.0, 0.0, unit)};
  const std::vector<std::string> titles = {"sigma_data", "sigma",
                                           "sigma_data (fan)", "sigma (fan)"};
  AtomicFileGroup group;  // all files of the frame, or none
  return WriteNpyFloat32(JoinPath(folder, name + ".sigma.npy"),
                         diagnosis.sigma_rad, error) &&
         WriteNpyFloat32(JoinPath(folder, name + ".sigma_data.npy"),
                         diagnosis.sigma_data_rad, error) &&
         WritePicture(JoinPath(folder, name + ".diagnosis.png"),
                      Montage(pictures, titles), error) &&
         WriteFileAtomically(JoinPath(folder, name + ".diagnosis.json"),
                             DiagnosisJson(name, options, diagnosis, context),
                             error) &&
         group.Commit(error);
}

}  // namespace fls3d
