#include "writers/solve_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <type_traits>

#include "io/atomic_file.h"
#include "io/motion_json.h"
#include "io/npy_file.h"
#include "io/pictures.h"
#include "writers/motion_picture.h"

namespace fls3d {

std::string SolveReportJson(const std::string& name,
                            const SolveSummary& summary,
                            const ElevationSolution& solution,
                            const ElevationErrorStats* truth,
                            const ElevationSolverOptions* options) {
  nlohmann::ordered_json j;
  j["frame"] = name;
  j["usable"] = summary.usable;
  j["termination"] = summary.termination;
  j["message"] = summary.message;
  j["initial_cost"] = summary.initial_cost;
  j["final_cost"] = summary.final_cost;
  j["costs"] = {{"photometric", summary.photometric_cost},
                {"ssim", summary.ssim_cost},
                {"smoothness", summary.smoothness_cost}};
  j["iterations"] = summary.iterations;
  j["wall_time_s"] = summary.total_seconds;
  // The coarser pyramid levels as one stage, then the finest level's.
  j["timings_s"] = {{"pyramid", summary.pyramid_seconds},
                    {"sweep", summary.sweep_seconds},
                    {"setup", summary.setup_seconds},
                    {"refine", summary.refine_seconds},
                    {"jacobian_evaluation", summary.jacobian_seconds},
                    {"linear_solver", summary.linear_solver_seconds},
                    {"motion_posterior", summary.motion_posterior_seconds},
                    {"self_check", summary.fit_seconds}};
  // How well the photometric model explains the data at the solution
  // (solver/photometric_fit.h; docs/format_extensions.md).
  j["fit"] = {{"num_pixels", summary.fit.num_pixels},
              {"residual_scale", summary.fit.residual_scale},
              {"noise_floor", summary.fit.noise_floor},
              {"scale_ratio", summary.fit.scale_ratio},
              {"flat_share", summary.fit.flat_share},
              {"poor", summary.fit.poor}};
  // The target's relative noise and the finest level's speckle smoothing it
  // chose (solver/speckle_filter.h).
  j["speckle"] = {{"relative_noise", summary.relative_noise},
                  {"smoothing_px", summary.speckle_smoothing_px}};
  j["num_parameters"] = summary.num_parameters;
  j["num_residual_blocks"] = summary.num_residual_blocks;
  j["pixels"] = {{"mask", solution.num_mask_pixels},
                 {"solved", solution.num_solved_pixels},
                 {"unseen", solution.num_unseen_pixels}};
  // Coarser pyramid levels that failed (solver/elevation_solver.h).
  j["failed_pyramid_levels"] = summary.failed_pyramid_levels;
  if (!solution.source_from_target.empty()) {
    j["refined_motions"] = RefinedMotionsJson(solution);
    j["elevation_error_from_motion"] = MotionElevationErrorJson(solution);
  }
  if (truth != nullptr) {
    // An error over no pixel is undefined: null, never 0 (issue 21, case 10).
    auto defined = [&](double v) {
      return truth->num_pixels > 0 ? nlohmann::ordered_json(v)
                                   : nlohmann::ordered_json();
    };
    j["ground_truth"] = {
        {"num_pixels", truth->num_pixels},
        {"num_truth_pixels", truth->num_truth_pixels},
        {"mae_rad", defined(truth->mae_rad)},
        {"median_abs_error_rad", defined(truth->median_abs_error_rad)}};
  }
  if (options != nullptr) {
    j["options"] = nlohmann::ordered_json::parse(SolverOptionsJson(*options));
  }
  return j.dump(2) + "\n";
}

namespace {

// Every option report.json records, with its key: visit(group, key, field),
// group "" for the top level, else the nested object ("sweep", ...).
template <typename Options, typename Visit>
void VisitRecordedOptions(Options& o, Visit&& visit) {
  visit("", "beta", o.beta);
  visit("", "lambda_r", o.lambda_r);
  visit("", "lambda_s", o.lambda_s);
  visit("", "photometric_l1_scale", o.photometric_l1_scale);
  visit("", "smoothness_l1_scale", o.smoothness_l1_scale);
  visit("", "use_ssim", o.use_ssim);
  visit("", "use_warp_cache", o.use_warp_cache);
  visit("", "ssim_constant_elevation_window", o.ssim_constant_elevation_window);
  visit("", "photometric_compensation", o.photometric_compensation);
  visit("", "compensation_bands", o.compensation_bands);
  visit("", "photometric_model", o.photometric_model);
  visit("gain_field", "range_nodes", o.gain_field.range_nodes);
  visit("gain_field", "azimuth_nodes", o.gain_field.azimuth_nodes);
  visit("gain_field", "prior_samples", o.gain_field.prior_samples);
  visit("gain_field", "min_intensity", o.gain_field.min_intensity);
  visit("gain_field", "outlier_scales", o.gain_field.outlier_scales);
  visit("gain_field", "robust_passes", o.gain_field.robust_passes);
  visit("gain_field", "beam_pattern", o.gain_field.beam_pattern);
  visit("gain_field", "beam_prior_sd", o.gain_field.beam_prior_sd);
  visit("gain_field", "beam_min_explained_share",
        o.gain_field.beam_min_explained_share);
  visit("gain_field", "beam_regressor_smoothing_px",
        o.gain_field.beam_regressor_smoothing_px);
  visit("", "speckle_smoothing_px", o.speckle_smoothing_px);
  visit("", "speckle_min_relative_noise", o.speckle_min_relative_noise);
  visit("", "finer_level_rounds", o.finer_level_rounds);
  visit("", "pyramid_levels", o.pyramid_levels);
  visit("", "use_sweep", o.use_sweep);
  visit("sweep", "num_hypotheses", o.sweep.num_hypotheses);
  visit("sweep", "window_radius", o.sweep.window_radius);
  visit("sweep", "cost", o.sweep.cost);  // its name (ToString)
  visit("sweep", "zncc_radius", o.sweep.zncc_radius);
  visit("sweep", "zncc_min_share", o.sweep.zncc_min_share);
  visit("", "initial_elevation_rad", o.initial_elevation_rad);
  visit("", "use_refinement", o.use_refinement);
  visit("", "linear_solver", o.linear_solver);  // its name (ToString)
  visit("", "max_iterations", o.max_iterations);
  visit("", "function_tolerance", o.function_tolerance);
  visit("", "reweighted_steps", o.reweighted_steps);
  visit("", "refine_motion", o.refine_motion);
  visit("", "motion_prior_rotation_rad", o.motion_prior_rotation_rad);
  visit("", "motion_prior_translation_m", o.motion_prior_translation_m);
  visit("", "motion_prior_weight", o.motion_prior_weight);
  visit("", "calibrate_motion_prior", o.calibrate_motion_prior);
  visit("", "motion_alignment_iterations", o.motion_alignment_iterations);
  visit("", "motion_alignment_starts_level", o.motion_alignment_starts_level);
  visit("", "motion_coarsest_level_only", o.motion_coarsest_level_only);
  // The self-check's thresholds: diagnose --solution's verdict.
  visit("fit", "max_scale_ratio", o.fit.max_scale_ratio);
  visit("fit", "max_flat_share", o.fit.max_flat_share);
  visit("fit", "window_radius", o.fit.window_radius);
}

// The options recorded by their names (ToString / *FromString).
template <typename T>
constexpr bool kIsNamed =
    std::is_same_v<T, LinearSolver> || std::is_same_v<T, SweepCost>;

bool FromName(const std::string& name, LinearSolver* field, std::string* why) {
  return LinearSolverFromString(name, field, why);
}
bool FromName(const std::string& name, SweepCost* field, std::string* why) {
  return SweepCostFromString(name, field, why);
}

template <typename T>
bool TypeFits(const nlohmann::json& value) {
  if constexpr (std::is_same_v<T, bool>) {
    return value.is_boolean();
  } else if constexpr (kIsNamed<T>) {
    return value.is_string();
  } else if constexpr (std::is_integral_v<T>) {
    return value.is_number_integer();
  } else {
    return value.is_number();
  }
}

const char* TypeName(const nlohmann::json&, bool) { return "true or false"; }
const char* TypeName(const nlohmann::json&, int) { return "an integer"; }
const char* TypeName(const nlohmann::json&, double) { return "a number"; }
const char* TypeName(const nlohmann::json&, LinearSolver) { return "a string"; }
const char* TypeName(const nlohmann::json&, SweepCost) { return "a string"; }

bool Recorded(const nlohmann::json& recorded, const std::string& group,
              const std::string& key) {
  if (group.empty()) return recorded.contains(key);
  return recorded.contains(group) && recorded[group].is_object() &&
         recorded[group].contains(key);
}

// Keys recorded since after "options" itself (e301d98): an older report
// without one was solved as the solver did before it, not with today's
// default. The beam-pattern term came with its key (9225072) and is on
// since d545475; reweighted steps came on with theirs (ff3a537), and so did
// the speckle smoothing (75a3fdb, its self-check too). The sweep cost was
// recorded since its option came (0b291e2): absent, it was the L1; so were
// the finer levels' rounds: absent, one; and the beam fit's regressor
// smoothing: absent, none.
void ApplySolverBeforeLaterKeys(const nlohmann::json& recorded,
                                ElevationSolverOptions* options) {
  if (!Recorded(recorded, "gain_field", "beam_pattern")) {
    options->gain_field.beam_pattern = false;
  }
  if (!Recorded(recorded, "", "reweighted_steps")) {
    options->reweighted_steps = false;
  }
  if (!Recorded(recorded, "", "speckle_smoothing_px")) {
    options->speckle_smoothing_px = 0.0;
  }
  if (!Recorded(recorded, "sweep", "cost")) {
    options->sweep.cost = SweepCost::kL1;  // the default until 2026-12-24
  }
  if (!Recorded(recorded, "", "finer_level_rounds")) {
    options->finer_level_rounds = 1;
  }
  if (!Recorded(recorded, "gain_field", "beam_regressor_smoothing_px")) {
    options->gain_field.beam_regressor_smoothing_px = 0.0;
  }
}

}  // namespace

std::string SolverOptionsJson(const ElevationSolverOptions& options) {
  nlohmann::ordered_json j;
  ElevationSolverOptions copy = options;
  VisitRecordedOptions(copy, [&](const std::string& group,
                                 const std::string& key, const auto& field) {
    nlohmann::ordered_json value;
    if constexpr (kIsNamed<std::decay_t<decltype(field)>>) {
      value = ToString(field);
    } else {
      value = field;
    }
    if (group.empty()) {
      j[key] = value;
    } else {
      j[group][key] = value;
    }
  });
  return j.dump();
}

bool ReadSolveReportOptions(const std::string& path,
                            ElevationSolverOptions* options, bool* found,
                            std::string* error) {
  *found = false;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return true;
  std::string text;
  if (!ReadFileToString(path, &text, error)) return false;
  const nlohmann::json report = nlohmann::json::parse(text, nullptr, false);
  if (report.is_discarded() || !report.is_object()) {
    *error = path + ": not a JSON object";
    return false;
  }
  if (!report.contains("options")) return true;
  const nlohmann::json& recorded = report["options"];
  if (!recorded.is_object()) {
    *error = path + ": key 'options': expected an object";
    return false;
  }
  ElevationSolverOptions read = *options;
  ApplySolverBeforeLaterKeys(recorded, &read);
  std::string bad;
  VisitRecordedOptions(read, [&](const std::string& group,
                                 const std::string& key, auto& field) {
    using T = std::decay_t<decltype(field)>;
    const std::string name = group.empty() ? key : group + "." + key;
    const nlohmann::json* value = nullptr;
    if (group.empty()) {
      if (recorded.contains(key)) value = &recorded[key];
    } else if (recorded.contains(group) && recorded[group].is_object() &&
               recorded[group].contains(key)) {
      value = &recorded[group][key];
    }
    if (value == nullptr || !bad.empty()) return;  // absent: keep the default
    if (!TypeFits<T>(*value)) {
      bad = "key 'options." + name + "': expected " + TypeName(*value, field);
      return;
    }
    if constexpr (kIsNamed<T>) {
      std::string why;
      if (!FromName(value->get<std::string>(), &field, &why)) {
        bad = "key 'options': " + why;
      }
    } else {
      field = value->get<T>();
    }
  });
  if (bad.empty() && !read.Check(&bad)) bad = "key 'options': " + bad;
  if (!bad.empty()) {
    *error = path + ": " + bad;
    return false;
  }
  *options = read;
  *found = true;
  return true;
}

std::string SolvedPointCloudPly(const SonarModel& sonar, const Image& target,
                                const ElevationSolution& solution) {
  std::string body;
  int count = 0;
  for (int i = 0; i < sonar.rows(); ++i) {
    for (int j = 0; j < sonar.cols(); ++j) {
      const float phi = solution.elevation_rad(i, j);
      if (!std::isfinite(phi)) continue;
      const Eigen::Vector3d p =
          PointFromPolar(sonar.RangeOfRow(double(i)),
                         sonar.AzimuthOfCol(double(j)), double(phi));
      const float xyz[3] = {float(p.x()), float(p.y()), float(p.z())};
      const uint8_t grey = static_cast<uint8_t>(std::lround(
          255.0 * std::min(std::max(double(target(i, j)), 0.0), 1.0)));
      char bytes[15];
      std::memcpy(bytes, xyz, 12);  // x86-64 and ARM64 are little-endian
      bytes[12] = bytes[13] = bytes[14] = static_cast<char>(grey);
      body.append(bytes, 15);
      ++count;
    }
  }
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\n"
         << "comment fls3d solved elevation, sonar frame (x forward, y "
            "positive azimuth, z = x cross y), metres\n"
         << "element vertex " << count << "\n"
         << "property float x\nproperty float y\nproperty float z\n"
         << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
         << "end_header\n";
  return header.str() + body;
}

bool WriteSolveOutputs(
    const std::string& folder, const std::string& name, const SonarModel& sonar,
    const Image& target, const ElevationSolution& solution,
    const SolveSummary& summary, const Image* truth,
    const ElevationSolverOptions& options, std::string* error,
    const std::vector<MotionVector>* true_motion_correction) {
  ElevationErrorStats stats;
  if (truth != nullptr)
    stats = CompareElevation(solution.elevation_rad, *truth);
  const double bound = sonar.max_elevation_rad();
  const int fan_width = 2 * sonar.cols() + 64;
  std::vector<Picture> pictures = {
      GreyPicture(target),
      ColourPicture(solution.elevation_rad, -bound, bound, "rad"),
      GreyPicture(FanView(sonar, target, fan_width)),
      ColourPicture(FanView(sonar, solution.elevation_rad, fan_width), -bound,
                    bound, "rad")};
  std::vector<std::string> titles = {"target", "elevation", "target (fan)",
                                     "elevation (fan)"};
  if (truth != nullptr) {
    Image abs_error(sonar.rows(), sonar.cols(), std::nanf(""));
    for (size_t p = 0; p < abs_error.size(); ++p) {
      abs_error.data()[p] =
          std::abs(solution.elevation_rad.data()[p] - truth->data()[p]);
    }
    const double top = std::max(0.02, 2.0 * stats.median_abs_error_rad);
    pictures.insert(pictures.begin() + 2,
                    ColourPicture(abs_error, 0.0, top, "rad"));
    titles.insert(titles.begin() + 2, "|error|");
    pictures.push_back(
        ColourPicture(FanView(sonar, abs_error, fan_width), 0.0, top, "rad"));
    titles.push_back("|error| (fan)");
  }
  // The report, written last, is the file that says the set is complete.
  AtomicFileGroup group;
  const bool written =
      WriteNpyFloat32(JoinPath(folder, name + ".elevation.npy"),
                      solution.elevation_rad, error) &&
      WriteFileAtomically(JoinPath(folder, name + ".ply"),
                          SolvedPointCloudPly(sonar, target, solution),
                          error) &&
      WritePicture(JoinPath(folder, name + ".solve.png"),
                   Montage(pictures, titles), error) &&
      (solution.motion_correction.empty() ||
       WritePicture(JoinPath(folder, name + ".motion.png"),
                    MotionCorrectionPicture(solution, true_motion_correction),
                    error)) &&
      WriteFileAtomically(
          JoinPath(folder, name + ".report.json"),
          SolveReportJson(name, summary, solution,
                          truth != nullptr ? &stats : nullptr, &options),
          error) &&
      group.Commit(error);
  // An earlier refine_motion solve's picture does not belong to this map.
  if (written && solution.motion_correction.empty()) {
    std::error_code ignored;
    std::filesystem::remove(JoinPath(folder, name + ".motion.png"), ignored);
  }
  return written;
}

}  // namespace fls3d
