#include "label/label_fingerprint.h"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "util/check_error.h"
#include "util/fnv1a.h"

namespace fls3d {
namespace {

using csv::FormatDouble;

std::string PoseText(const FramePose& frame) {
  const Rigid3d& pose = frame.world_from_sonar;
  std::ostringstream s;
  s << frame.name;
  for (double v : {pose.translation.x(), pose.translation.y(),
                   pose.translation.z(), pose.rotation.x(), pose.rotation.y(),
                   pose.rotation.z(), pose.rotation.w()}) {
    s << "," << FormatDouble(v);
  }
  // frames.csv's navigation σ sets refine_motion's prior; only when given,
  // so that fingerprints of frames without it stay as they were.
  if (frame.rot_sigma_rad != 0.0 || frame.trans_sigma_m != 0.0) {
    s << ",sigma," << FormatDouble(frame.rot_sigma_rad) << ","
      << FormatDouble(frame.trans_sigma_m);
  }
  return s.str();
}

// The file's bytes under `tag`; a missing optional file adds "absent".
bool AddFile(const std::string& tag, const std::string& path, bool optional,
             Fnv1a* hash, std::string* error) {
  std::error_code ec;
  if (optional && !std::filesystem::exists(path, ec)) {
    hash->AddField(tag, "absent");
    return true;
  }
  std::string bytes;
  if (!ReadFileToString(path, &bytes, error)) return false;
  hash->AddField(tag, bytes);
  return true;
}

}  // namespace

std::string LabelOptionsText(const LabelFrameOptions& options) {
  const ElevationSolverOptions& s = options.solver;
  const DiagnosisOptions& d = options.diagnosis;
  std::ostringstream t;
  t << "beta=" << FormatDouble(s.beta)
    << " lambda_r=" << FormatDouble(s.lambda_r)
    << " lambda_s=" << FormatDouble(s.lambda_s)
    << " photometric_l1_scale=" << FormatDouble(s.photometric_l1_scale)
    << " smoothness_l1_scale=" << FormatDouble(s.smoothness_l1_scale)
    << " use_ssim=" << s.use_ssim << " use_warp_cache=" << s.use_warp_cache
    << " ssim_constant_window=" << s.ssim_constant_elevation_window
    << " compensation=" << s.photometric_compensation
    << " compensation_bands=" << s.compensation_bands
    << " pyramid_levels=" << s.pyramid_levels << " use_sweep=" << s.use_sweep
    << " sweep_hypotheses=" << s.sweep.num_hypotheses
    << " sweep_window_radius=" << s.sweep.window_radius
    << " initial_elevation_rad=" << FormatDouble(s.initial_elevation_rad)
    << " use_refinement=" << s.use_refinement
    << " linear_solver=" << ToString(s.linear_solver)
    << " max_iterations=" << s.max_iterations
    << " function_tolerance=" << FormatDouble(s.function_tolerance)
    << " reweighted_steps=" << s.reweighted_steps
    << " observable_sigma_fraction="
    << FormatDouble(d.observable_sigma_fraction)
    << " degenerate_below=" << FormatDouble(d.degenerate_below)
    << " effective_from=" << FormatDouble(d.effective_from)
    << " posterior=" << d.posterior
    << " scale_discrepancy=" << d.scale_discrepancy << ","
    << d.scale_discrepancy_iterations;
  // The photometric model, the sweep's cost and the fit self-check (whose
  // verdict decides whether a frame trains at all) change the labels too.
  const GainFieldOptions& g = s.gain_field;
  t << " photometric_model=" << s.photometric_model
    << " gain_field=" << g.range_nodes << "x" << g.azimuth_nodes << ","
    << FormatDouble(g.prior_samples) << "," << FormatDouble(g.min_intensity)
    << "," << FormatDouble(g.outlier_scales) << "," << g.robust_passes
    << " beam=" << g.beam_pattern << "," << FormatDouble(g.beam_prior_sd) << ","
    << FormatDouble(g.beam_min_explained_share) << ","
    << FormatDouble(g.beam_regressor_smoothing_px)
    << " speckle=" << FormatDouble(s.speckle_smoothing_px) << ","
    << FormatDouble(s.speckle_min_relative_noise)
    << " finer_level_rounds=" << s.finer_level_rounds
    << " sweep_cost=" << ToString(s.sweep.cost) << "," << s.sweep.zncc_radius
    << "," << FormatDouble(s.sweep.zncc_min_share)
    << " fit=" << FormatDouble(s.fit.max_scale_ratio) << ","
    << FormatDouble(s.fit.max_flat_share) << "," << s.fit.window_radius;
  // Only with refine_motion, so that the default's fingerprints stay.
  if (s.refine_motion) {
    t << " refine_motion=1 motion_prior_rotation_rad="
      << FormatDouble(s.motion_prior_rotation_rad)
      << " motion_prior_translation_m="
      << FormatDouble(s.motion_prior_translation_m)
      << " motion_prior_weight=" << FormatDouble(s.motion_prior_weight)
      << " calibrate_motion_prior=" << s.calibrate_motion_prior;
    // Only when not the defaults, so that those fingerprints stay.
    const ElevationSolverOptions defaults;
    if (s.motion_alignment_iterations != defaults.motion_alignment_iterations) {
      t << " motion_alignment=" << s.motion_alignment_iterations << ","
        << s.motion_alignment_starts_level;
    }
    if (s.motion_coarsest_level_only) t << " motion_coarsest_level_only=1";
  }
  // The training mask's σ threshold; only when not the default, as above.
  if (options.max_sigma_fraction != LabelFrameOptions().max_sigma_fraction) {
    t << " max_sigma_fraction=" << FormatDouble(options.max_sigma_fraction);
  }
  return t.str();
}

bool LabelFingerprint(const LabelFrameOptions& options,
                      const Sequence& sequence, const Triplet& triplet,
                      std::string* fingerprint, std::string* error) {
  Fnv1a hash;
  hash.AddField("options", LabelOptionsText(options));
  if (!AddFile("sonar.json", JoinPath(sequence.root, "sonar.json"), false,
               &hash, error)) {
    return false;
  }
  for (const std::string* name :
       {&triplet.target, &triplet.prev, &triplet.next}) {
    const int index = sequence.FrameIndex(*name);
    if (index < 0) {
      return check::Fail(error, "frame '" + *name + "' is not in frames.csv");
    }
    hash.AddField("pose", PoseText(sequence.frames[index]));
    if (!AddFile("image", sequence.ImagePath(*name), false, &hash, error) ||
        !AddFile("mask", sequence.MaskPath(*name), true, &hash, error)) {
      return false;
    }
  }
  if (!AddFile("truth", sequence.ElevationPath(triplet.target), true, &hash,
               error)) {
    return false;
  }
  *fingerprint = hash.Hex();
  return true;
}

}  // namespace fls3d
