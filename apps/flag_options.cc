#include "apps/flag_options.h"

#include <gflags/gflags.h>
#include <unistd.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <iostream>
#include <sstream>

#include "apps/flag_errors.h"
#include "apps/flags.h"
#include "solver/sonar_model.h"
#include "util/check_error.h"
#include "util/thread_pool.h"

namespace fls3d {
namespace {

std::string CurrentValue(const char* flag) {
  gflags::CommandLineFlagInfo info;
  return gflags::GetCommandLineFlagInfo(flag, &info) ? info.current_value
                                                     : std::string("?");
}

void ApplyMotionFlags(ElevationSolverOptions* options) {
  options->refine_motion = FLAGS_refine_motion;
  options->motion_prior_rotation_rad = DegToRad(FLAGS_motion_prior_rot_deg);
  options->motion_prior_translation_m = FLAGS_motion_prior_trans_m;
}

bool Checked(const ElevationSolverOptions& options, std::string* error) {
  std::string why;
  return options.Check(&why) ||
         check::Fail(error, FlagError(SolverFieldFlags(), why, CurrentValue));
}

}  // namespace

int ThreadsFromFlags() { return ResolveThreadCount(FLAGS_threads); }

bool SolverOptionsFromFlags(ElevationSolverOptions* options,
                            std::string* error) {
  *options = ElevationSolverOptions();
  options->beta = FLAGS_beta;
  options->lambda_r = FLAGS_lambda_r;
  options->lambda_s = FLAGS_lambda_s;
  options->use_ssim = FLAGS_ssim;
  options->ssim_constant_elevation_window = FLAGS_ssim_constant_window;
  options->use_sweep = FLAGS_sweep;
  options->pyramid_levels = FLAGS_pyramid_levels;
  options->use_refinement = FLAGS_refine;
  options->sweep.num_hypotheses = FLAGS_sweep_hypotheses;
  options->max_iterations = FLAGS_max_iterations;
  options->reweighted_steps = FLAGS_reweighted_steps;
  options->photometric_compensation = FLAGS_compensation;
  options->photometric_model = FLAGS_photometric_model;
  options->speckle_smoothing_px = FLAGS_speckle_smoothing_px;
  options->speckle_min_relative_noise = FLAGS_speckle_min_relative_noise;
  options->finer_level_rounds = FLAGS_finer_level_rounds;
  std::string why;
  if (!LinearSolverFromString(FLAGS_linear_solver, &options->linear_solver,
                              &why) ||
      !SweepCostFromString(FLAGS_sweep_cost, &options->sweep.cost, &why)) {
    return check::Fail(error, FlagError(SolverFieldFlags(), why, CurrentValue));
  }
  ApplyMotionFlags(options);
  options->num_threads = ThreadsFromFlags();
  return Checked(*options, error);
}

bool DiagnoseSolverOptionsFromFlags(ElevationSolverOptions* options,
                                    std::string* error) {
  *options = ElevationSolverOptions();
  ApplyMotionFlags(options);
  options->num_threads = ThreadsFromFlags();
  return Checked(*options, error);
}

bool DiagnosisOptionsFromFlags(DiagnosisOptions* options, std::string* error) {
  *options = DiagnosisOptions();
  options->observable_sigma_fraction = FLAGS_observable_sigma_fraction;
  options->degenerate_below = FLAGS_degenerate_below;
  options->effective_from = FLAGS_effective_from;
  options->posterior = FLAGS_posterior;
  options->scale_discrepancy = FLAGS_scale_discrepancy;
  options->scale_discrepancy_iterations = FLAGS_scale_discrepancy_iterations;
  std::string why;
  return options->Check(&why) ||
         check::Fail(error,
                     FlagError(DiagnosisFieldFlags(), why, CurrentValue));
}

bool LabelRunOptionsFromFlags(LabelRunOptions* options, std::string* error) {
  *options = LabelRunOptions();
  if (!SolverOptionsFromFlags(&options->frame.solver, error) ||
      !DiagnosisOptionsFromFlags(&options->frame.diagnosis, error)) {
    return false;
  }
  if (!FLAGS_solution.empty() || !FLAGS_posterior) {
    return check::Fail(error,
                       "flags --solution and --posterior do not apply to "
                       "label (it solves every frame and needs the posterior "
                       "sigma)");
  }
  options->frame_name = FLAGS_frame;
  options->num_workers = ThreadsFromFlags();
  std::string why;
  if (!ParseShard(FLAGS_shard, &options->shard, &why)) {
    return check::Fail(error, "flag --shard = " + why);
  }
  options->progress = &std::cerr;
  options->progress_terminal = ::isatty(STDERR_FILENO) == 1;
  options->progress_interval_s = FLAGS_progress_interval_s;
  return options->Check(&why) ||
         check::Fail(error, FlagError(LabelRunFieldFlags(), why, CurrentValue));
}

bool MotionFieldFromFlags(MotionFlags* motion, MotionFieldSweepOptions* sweep,
                          std::string* error) {
  motion->tx = FLAGS_tx;
  motion->ty = FLAGS_ty;
  motion->tz = FLAGS_tz;
  motion->wx_deg = FLAGS_wx;
  motion->wy_deg = FLAGS_wy;
  motion->wz_deg = FLAGS_wz;
  sweep->range_m = FLAGS_range_m;
  sweep->elevation_deg = FLAGS_elevation_deg;
  sweep->azimuth_min_deg = FLAGS_azimuth_min_deg;
  sweep->azimuth_max_deg = FLAGS_azimuth_max_deg;
  sweep->azimuth_step_deg = FLAGS_azimuth_step_deg;
  // Both Check()s name the flags already (--tx, --range_m, ...).
  return motion->Check(error) && sweep->Check(error);
}

bool GenerateOptionsFromFlags(GenerateOptions* options, std::string* error) {
  using check::Fail;
  using check::Num;
  if (FLAGS_recipe.empty()) {
    return Fail(error, "--recipe is required (e.g. datasets/recipes/wx.json)");
  }
  if (FLAGS_output.empty()) {
    return Fail(error, "--output is required (the sequence folder to create)");
  }
  if (FLAGS_split != "train" && FLAGS_split != "val" && FLAGS_split != "test" &&
      FLAGS_split != "all") {
    return Fail(error, "--split = '" + FLAGS_split +
                           "' must be train, val, test or all");
  }
  if (FLAGS_scale != "default" && FLAGS_scale != "table1") {
    return Fail(error,
                "--scale = '" + FLAGS_scale + "' must be default or table1");
  }
  if (FLAGS_seed < -1) {
    return Fail(error, "--seed = " + std::to_string(FLAGS_seed) +
                           " must be >= 0 (or -1 = the recipe's)");
  }
  // NaN fails every comparison: it used to mean "keep" silently.
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"speckle_sigma", FLAGS_speckle_sigma},
        {"gaussian_sigma", FLAGS_gaussian_sigma}}) {
    if (!(value >= 0.0 || value == -1.0) || !std::isfinite(value)) {
      return Fail(error, std::string("--") + name + " = " + Num(value) +
                             " must be a finite number >= 0 (or -1 = the "
                             "recipe's)");
    }
  }
  *options = GenerateOptions();
  options->table1_size = FLAGS_scale == "table1";
  options->triplets = FLAGS_triplets;  // >= 0 by its bound (FlagBounds)
  options->num_threads = ThreadsFromFlags();
  options->pose_noise_rot_deg = FLAGS_pose_noise_rot_deg;
  options->pose_noise_trans_m = FLAGS_pose_noise_trans_m;
  std::string why;
  if (!options->Check(&why)) return Fail(error, "--" + why);
  return true;
}

bool ApplyRecipeFlags(Recipe* recipe, std::vector<std::string>* splits,
                      std::string* error) {
  if (FLAGS_seed >= 0) recipe->seed = static_cast<uint64_t>(FLAGS_seed);
  if (FLAGS_speckle_sigma >= 0.0) {
    recipe->noise.speckle_looks =
        FLAGS_speckle_sigma > 0.0
            ? 1.0 / (FLAGS_speckle_sigma * FLAGS_speckle_sigma)
            : 0.0;
  }
  if (FLAGS_gaussian_sigma >= 0.0) {
    recipe->noise.gaussian_sigma = FLAGS_gaussian_sigma;
  }
  std::string why;
  if (!recipe->noise.Check(&why)) {
    return check::Fail(error, "noise flags: " + why);
  }
  splits->clear();
  if (FLAGS_split == "all") {
    for (const SplitSpec& split : recipe->splits) splits->push_back(split.name);
  } else if (recipe->FindSplit(FLAGS_split) == nullptr) {
    return check::Fail(error, FLAGS_recipe + ": splits." + FLAGS_split +
                                  " is not defined in this recipe");
  } else {
    splits->push_back(FLAGS_split);
  }
  return true;
}

namespace {

bool ParseIndex(const std::string& text, int64_t* value) {
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, *value);
  return result.ec == std::errc() && result.ptr == end && *value >= 0;
}

// "a:b", "a:", ":b" -> [a, b), b = -1 for the end of the file.
bool ParseFrames(const std::string& text, ArisImportOptions* options,
                 std::string* error) {
  if (text.empty()) return true;
  const size_t colon = text.find(':');
  const std::string a = text.substr(0, colon);
  const std::string b =
      colon == std::string::npos ? std::string("?") : text.substr(colon + 1);
  if ((!a.empty() && !ParseIndex(a, &options->begin_frame)) ||
      (!b.empty() && !ParseIndex(b, &options->end_frame))) {
    return check::Fail(
        error, "--frames '" + text + "': expected a:b (half-open, a: or :b)");
  }
  return true;
}

}  // namespace

bool ArisImportOptionsFromFlags(ArisImportOptions* options,
                                std::string* error) {
  if (FLAGS_input.empty()) {
    return check::Fail(error, "--input FILE.aris is required");
  }
  if (FLAGS_output.empty())
    return check::Fail(error, "--output SEQ is required");
  *options = ArisImportOptions();
  options->range_bins = FLAGS_range_bins;
  options->poses_path = FLAGS_poses;
  options->pose_tolerance_s = FLAGS_pose_tolerance_s;
  options->beam_table_path = FLAGS_beam_table;
  options->elevation_aperture_deg = FLAGS_elevation_aperture_deg;
  options->model = FLAGS_model;
  options->preview_width_px = FLAGS_preview_width_px;
  // ArisImportOptions::Check names the flags already (--range-bins, ...).
  return ParseFrames(FLAGS_frames, options, error) && options->Check(error);
}

#ifdef FLS3D_WITH_TORCH
namespace {

const FieldFlags& DistillFields() {
  static const FieldFlags fields = {
      {"base_channels", "base_channels"},
      {"levels", "levels"},
      {"hypotheses", "hypotheses"},
      {"input_stride", "input_stride"},
      {"epochs", "epochs"},
      {"finetune_epochs", "finetune_epochs"},
      {"batch_size", "batch_size"},
      {"learning_rate", "learning_rate"},
      {"finetune_learning_rate", "finetune_learning_rate"},
      {"val_fraction", "val_fraction"},
      {"max_epochs_this_run", "max_epochs_this_run"},
  };
  return fields;
}

}  // namespace

bool DistillOptionsFromFlags(DistillOptions* options,
                             LabelSetOptions* set_options, std::string* error) {
  if (FLAGS_labels.empty()) return check::Fail(error, "--labels is required");
  if (FLAGS_output.empty()) {
    return check::Fail(error, "--output (the model file) is required");
  }
  *options = DistillOptions();
  options->net.base_channels = FLAGS_base_channels;
  options->net.levels = FLAGS_levels;
  options->net.hypotheses = FLAGS_hypotheses;
  options->net.input_stride = FLAGS_input_stride;
  if (FLAGS_inputs == "image") {
    options->net.num_sources = 0;
  } else if (FLAGS_inputs == "triplet") {
    options->net.num_sources = 2;
  } else {
    return check::Fail(error, "flag --inputs = '" + FLAGS_inputs +
                                  "' is neither 'image' nor 'triplet'");
  }
  options->net.seed = FLAGS_train_seed;
  options->epochs = FLAGS_epochs;
  options->finetune_epochs = FLAGS_finetune_epochs;
  options->batch_size = FLAGS_batch_size;
  options->learning_rate = FLAGS_learning_rate;
  options->finetune_learning_rate = FLAGS_finetune_learning_rate;
  options->val_fraction = FLAGS_val_fraction;
  options->seed = FLAGS_train_seed;
  options->max_epochs_this_run = FLAGS_max_epochs_this_run;
  options->progress = &std::cerr;
  options->progress_terminal = isatty(STDERR_FILENO) != 0;
  *set_options = LabelSetOptions();
  set_options->dataset = FLAGS_dataset;
  std::string why;
  return options->Check(&why) ||
         check::Fail(error, FlagError(DistillFields(), why, CurrentValue));
}
#endif  // FLS3D_WITH_TORCH

std::vector<std::string> SplitFlagList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

bool RequireFlags(const std::vector<std::string>& names, std::string* error) {
  for (const std::string& name : names) {
    if (CurrentValue(name.c_str()).empty()) {
      return check::Fail(error, "--" + name + " is required");
    }
  }
  return true;
}

}  // namespace fls3d
