#include "apps/flag_errors.h"

#include <cctype>

namespace fls3d {
namespace {

bool IsWordChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
}

const FieldFlag* FindField(const FieldFlags& fields, const std::string& word) {
  for (const FieldFlag& f : fields) {
    if (word == f.field) return &f;
  }
  return nullptr;
}

}  // namespace

// The fields of ElevationSolverOptions that flags set (with LabelFrame's
// and LabelRun's prefixes stripped by the caller).
const FieldFlags& SolverFieldFlags() {
  static const FieldFlags fields = {
      {"beta", "beta"},
      {"lambda_r", "lambda_r"},
      {"lambda_s", "lambda_s"},
      {"use_ssim", "ssim"},
      {"ssim_constant_elevation_window", "ssim_constant_window"},
      {"pyramid_levels", "pyramid_levels"},
      {"use_sweep", "sweep"},
      {"use_refinement", "refine"},
      {"sweep.num_hypotheses", "sweep_hypotheses"},
      {"sweep_cost", "sweep_cost"},
      {"photometric_compensation", "compensation"},
      {"photometric_model", "photometric_model"},
      {"speckle_smoothing_px", "speckle_smoothing_px"},
      {"speckle_min_relative_noise", "speckle_min_relative_noise"},
      {"finer_level_rounds", "finer_level_rounds"},
      {"max_iterations", "max_iterations"},
      {"linear_solver", "linear_solver"},
      {"refine_motion", "refine_motion"},
      {"motion_prior_rotation_rad", "motion_prior_rot_deg", true},
      {"motion_prior_translation_m", "motion_prior_trans_m"},
      {"num_threads", "threads"},
  };
  return fields;
}

const FieldFlags& DiagnosisFieldFlags() {
  static const FieldFlags fields = {
      {"observable_sigma_fraction", "observable_sigma_fraction"},
      {"degenerate_below", "degenerate_below"},
      {"effective_from", "effective_from"},
      {"posterior", "posterior"},
      {"scale_discrepancy", "scale_discrepancy"},
      {"scale_discrepancy_iterations", "scale_discrepancy_iterations"},
  };
  return fields;
}

const FieldFlags& LabelRunFieldFlags() {
  static const FieldFlags fields = {
      {"num_workers", "threads"},
      {"progress_interval_s", "progress_interval_s"},
  };
  return fields;
}

std::string FlagError(
    const FieldFlags& fields, const std::string& message,
    const std::function<std::string(const char* flag)>& flag_value) {
  std::string out;
  size_t i = 0;
  bool first_word = true;
  while (i < message.size()) {
    if (!IsWordChar(message[i])) {
      out += message[i++];
      continue;
    }
    size_t end = i;
    while (end < message.size() && IsWordChar(message[end])) ++end;
    const std::string word = message.substr(i, end - i);
    const FieldFlag* field = FindField(fields, word);
    if (field == nullptr) {
      out += word;
    } else if (first_word && i == 0) {
      out += "flag --" + std::string(field->flag);
      // "field = VALUE must ...": in other units the value is the flag's.
      const std::string equals = " = ";
      const size_t must = message.find(" must", end);
      if (field->converted &&
          message.compare(end, equals.size(), equals) == 0 &&
          must != std::string::npos) {
        out += equals + flag_value(field->flag);
        end = must;
      }
    } else {
      out += "--" + std::string(field->flag);
    }
    first_word = false;
    i = end;
  }
  return out;
}

}  // namespace fls3d
