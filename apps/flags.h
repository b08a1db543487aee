// The flags of `fls3d` (defined in flags.cc), for the commands and
// flag_options.cc.
#ifndef FLS3D_APPS_FLAGS_H_
#define FLS3D_APPS_FLAGS_H_

#include <gflags/gflags.h>

// Shared by the commands that read or write a sequence folder (the lists in
// commands.cc say which).
DECLARE_string(dataset);
DECLARE_string(frame);
DECLARE_string(output);
DECLARE_int32(threads);

// The solver (solve, label; docs/format_extensions.md: report.json's
// "options").
DECLARE_double(beta);
DECLARE_double(lambda_r);
DECLARE_double(lambda_s);
DECLARE_bool(ssim);
DECLARE_bool(ssim_constant_window);
DECLARE_int32(pyramid_levels);
DECLARE_bool(sweep);
DECLARE_bool(refine);
DECLARE_int32(sweep_hypotheses);
DECLARE_bool(compensation);
DECLARE_bool(photometric_model);
DECLARE_double(speckle_smoothing_px);
DECLARE_double(speckle_min_relative_noise);
DECLARE_string(sweep_cost);
DECLARE_int32(finer_level_rounds);
DECLARE_int32(max_iterations);
DECLARE_bool(reweighted_steps);
DECLARE_string(linear_solver);

// The motion refinement (solve, label, diagnose).
DECLARE_bool(refine_motion);
DECLARE_double(motion_prior_rot_deg);
DECLARE_double(motion_prior_trans_m);

// The diagnosis (diagnose; filter and label take the thresholds).
DECLARE_string(solution);
DECLARE_double(observable_sigma_fraction);
DECLARE_double(degenerate_below);
DECLARE_double(effective_from);
DECLARE_bool(posterior);
DECLARE_bool(scale_discrepancy);
DECLARE_int32(scale_discrepancy_iterations);

// label.
DECLARE_string(shard);
DECLARE_string(merge);
DECLARE_double(progress_interval_s);

// eval.
DECLARE_string(predictions);

// simulate.
DECLARE_string(recipe);
DECLARE_string(split);
DECLARE_string(scale);
DECLARE_int64(seed);
DECLARE_int32(triplets);
DECLARE_double(speckle_sigma);
DECLARE_double(pose_noise_rot_deg);
DECLARE_double(pose_noise_trans_m);
DECLARE_double(gaussian_sigma);

// motion-field.
DECLARE_string(sonar);
DECLARE_double(range_m);
DECLARE_double(elevation_deg);
DECLARE_double(tx);
DECLARE_double(ty);
DECLARE_double(tz);
DECLARE_double(wx);
DECLARE_double(wy);
DECLARE_double(wz);
DECLARE_double(azimuth_min_deg);
DECLARE_double(azimuth_max_deg);
DECLARE_double(azimuth_step_deg);
DECLARE_bool(verdict);

// import-aris.
DECLARE_string(input);
DECLARE_int32(range_bins);
DECLARE_string(frames);
DECLARE_string(poses);
DECLARE_double(pose_tolerance_s);
DECLARE_string(beam_table);
DECLARE_double(elevation_aperture_deg);
DECLARE_int32(preview_width_px);

// --model: taken by import-aris (the ARIS model) and infer (the network file);
// gflags has one namespace, so it is one flag.
DECLARE_string(model);

// distill (LibTorch builds only).
#ifdef FLS3D_WITH_TORCH
DECLARE_string(labels);
DECLARE_int32(epochs);
DECLARE_int32(finetune_epochs);
DECLARE_int32(batch_size);
DECLARE_double(learning_rate);
DECLARE_double(finetune_learning_rate);
DECLARE_double(val_fraction);
DECLARE_int32(base_channels);
DECLARE_int32(levels);
DECLARE_string(inputs);
DECLARE_int32(hypotheses);
DECLARE_int32(input_stride);
DECLARE_uint64(train_seed);
DECLARE_int32(max_epochs_this_run);
#endif  // FLS3D_WITH_TORCH

#endif  // FLS3D_APPS_FLAGS_H_
