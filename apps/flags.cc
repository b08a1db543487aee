// Every flag of the `fls3d` binary, grouped by the commands that take them.
// A flag belongs to a command only through the command's list in
// commands.cc (apps/command_test.cc fails on a flag no command lists);
// the flag -> options conversion is apps/flag_options.cc.
#include "apps/flags.h"

// Shared by the commands that read or write a sequence folder (the lists in
// commands.cc say which).
DEFINE_string(dataset, "", "Sequence folder to read (FORMAT.md layout).");
DEFINE_string(frame, "",
              "Target frame NAME to process; empty = every triplet.");
DEFINE_string(output, "", "Folder for the outputs (created if missing).");
DEFINE_int32(threads, 0,
             "Threads to use; 0 = all cores (results do not depend on it).");

// The solver (solve, label; docs/format_extensions.md: report.json's
// "options").
DEFINE_double(beta, 0.3, "SSIM share of the reconstruction loss (Eq. 15).");
DEFINE_double(lambda_r, 2.0, "Reconstruction weight λ_r (Eq. 17).");
DEFINE_double(lambda_s, 1.0, "Smoothness weight λ_s (Eq. 17).");
DEFINE_bool(ssim, true, "Use the SSIM term (off: L1 + smoothness only).");
DEFINE_bool(ssim_constant_window, true,
            "SSIM windows warped with the centre's elevation (one parameter "
            "per residual); false = per-pixel elevations (9 parameters).");
DEFINE_int32(pyramid_levels, 2,
             "Coarse-to-fine levels (1 = none); the sweep runs at the "
             "coarsest.");
DEFINE_bool(sweep, true, "Initialize with the discrete elevation sweep.");
DEFINE_bool(refine, true, "Refine with Ceres after initialization.");
DEFINE_int32(sweep_hypotheses, 57, "Elevation hypotheses of the sweep.");
DEFINE_string(sweep_cost, "zncc",
              "The sweep's cost: l1, or zncc (brightness-invariant patch "
              "correlation).");
DEFINE_bool(compensation, false,
            "Photometric compensation: a gain per source and band of range "
            "rows, fitted at the start elevations and refitted at those of a "
            "first refinement round.");
DEFINE_bool(photometric_model, true,
            "Smooth per-source gain field (range x azimuth) fitted robustly "
            "with the elevation; false = the solver before issue 14.");
DEFINE_double(speckle_smoothing_px, 1.0,
              "Gaussian smoothing [px] of the finest pyramid level's images "
              "when the target is speckled (0 = never).");
DEFINE_double(speckle_min_relative_noise, 0.1,
              "The target's relative noise (log-intensity steps along "
              "range) from which speckle_smoothing_px applies.");
DEFINE_int32(finer_level_rounds, 1,
             "Refinement rounds at a pyramid level that starts from a "
             "coarser level's map, sharing its iterations; the photometric "
             "model is refitted before each round after the first (1 = one "
             "refinement per finer level).");
DEFINE_int32(max_iterations, 5, "Ceres iterations at most, per pyramid level.");
DEFINE_bool(reweighted_steps, true,
            "Steps on the robust L1 terms from their reweighted model (off: "
            "the Gauss-Newton model of the folded residual, the solver "
            "before issue 17).");
DEFINE_string(linear_solver, "eigen_sparse_normal_cholesky",
              "Ceres linear solver: eigen_sparse_normal_cholesky, "
              "sparse_normal_cholesky (SuiteSparse's CHOLMOD) or cgnr.");

// The motion refinement (solve, label, diagnose).
DEFINE_bool(refine_motion, false,
            "Refine each source's motion jointly with the elevation, under a "
            "Gaussian prior at the navigation's (docs/motion_refinement.md).");
DEFINE_double(motion_prior_rot_deg, 0.3,
              "Prior sigma of the navigation's relative rotation, per axis "
              "[deg]; frames.csv's optional sigma columns override it.");
DEFINE_double(motion_prior_trans_m, 0.005,
              "Prior sigma of the navigation's relative translation, per "
              "axis [m]; frames.csv's optional sigma columns override it.");

// The diagnosis (diagnose; filter and label take the thresholds).
DEFINE_string(solution, "",
              "Folder of an earlier `fls3d solve` (NAME.elevation.npy); "
              "empty = solve each triplet now with the solver's defaults.");
DEFINE_double(observable_sigma_fraction, 0.2,
              "A pixel is observable when sigma_data < this x aperture.");
DEFINE_double(degenerate_below, 0.02,
              "Verdict 'degenerate' below this observable fraction.");
DEFINE_double(effective_from, 0.25,
              "Verdict 'effective' from this observable fraction ('weak' "
              "between).");
DEFINE_bool(posterior, true,
            "Also the posterior sigma of the full problem (selected "
            "inversion).");
DEFINE_bool(scale_discrepancy, true,
            "The posterior sigma also counts the model error the solver's "
            "two finest scales disagree by (docs/sigma.md); false = the "
            "Laplace approximation alone.");
DEFINE_int32(scale_discrepancy_iterations, 1,
             "Iterations of the coarse re-solve behind --scale_discrepancy "
             "(>= 0).");

// label.
DEFINE_string(shard, "",
              "Label only shard i/N of the triplets (those whose index in the "
              "sequence's triplet list is i modulo N; e.g. 0/4); empty = all.");
DEFINE_string(merge, "",
              "Comma-separated output folders of shard runs: write one "
              "manifest.csv over them into --output instead of labelling.");
DEFINE_double(progress_interval_s, 10.0,
              "Seconds between progress lines when stderr is not a terminal.");

// eval.
DEFINE_string(predictions, "",
              "Folder of predicted NAME.elevation.npy maps (fls3d solve "
              "--output), one per target frame evaluated.");

// simulate.
DEFINE_string(recipe, "", "Dataset recipe JSON (datasets/recipes/*.json).");
DEFINE_string(split, "test",
              "Split to render: train, val, test, or all (then --output/train, "
              "--output/val, --output/test).");
DEFINE_string(scale, "default",
              "Dataset size: default (the recipe's small sizes) or table1 "
              "(the paper's Table I: 3000 train, 1500 val, 1500 test).");
DEFINE_int64(seed, -1,
             "Overrides the recipe's seed (poses, motions, noise); -1 = keep. "
             "Terrains follow their terrain_seeds.");
DEFINE_int32(triplets, 0,
             "Overrides the number of triplets per split; 0 = keep.");
DEFINE_double(speckle_sigma, -1.0,
              "Overrides the recipe's speckle: relative standard deviation of "
              "the unit-mean gamma speckle (looks = 1/sigma^2; 0 = none); "
              "-1 = keep.");
DEFINE_double(gaussian_sigma, -1.0,
              "Overrides the recipe's additive Gaussian noise [intensity]; "
              "0 = none; -1 = keep.");
DEFINE_double(pose_noise_rot_deg, 0.0,
              "Navigation noise: frames.csv's poses perturbed per axis by "
              "Gaussian rotations of this sigma [deg] (with "
              "--pose_noise_trans_m; the frames are rendered from the true "
              "poses, kept in frames_true.csv). 0 = exact poses.");
DEFINE_double(pose_noise_trans_m, 0.0,
              "Navigation noise: per-axis Gaussian translation sigma [m] of "
              "frames.csv's poses (with --pose_noise_rot_deg). 0 = exact.");

// motion-field.
DEFINE_string(sonar, "",
              "sonar.json for ρ and γ; empty = the built-in ARIS Explorer "
              "3000-like sensor (128 beams over 30°, 512 bins of 3 mm).");
DEFINE_double(range_m, 3.5, "Range r of the pixel [m].");
DEFINE_double(elevation_deg, 3.5, "Elevation φ of the pixel [deg].");
DEFINE_double(tx, 0.0, "Translation t_x [m].");
DEFINE_double(ty, 0.0, "Translation t_y [m].");
DEFINE_double(tz, 0.0, "Translation t_z [m].");
DEFINE_double(wx, 0.0, "Rotation ω_x [deg].");
DEFINE_double(wy, 0.0, "Rotation ω_y [deg].");
DEFINE_double(wz, 0.0, "Rotation ω_z [deg].");
DEFINE_double(azimuth_min_deg, -15.0, "First azimuth θ of the sweep [deg].");
DEFINE_double(azimuth_max_deg, 15.0, "Last azimuth θ of the sweep [deg].");
DEFINE_double(azimuth_step_deg, 0.5, "Azimuth step of the sweep [deg].");
DEFINE_bool(verdict, false,
            "Instead of the sweep: how far an elevation change across the "
            "whole aperture moves pixels under this per-frame motion, over "
            "the whole fan (--range_m, --elevation_deg and --azimuth_* are "
            "then unused), and the verdict degenerate / weak / effective; "
            "with --output, writes verdict.json and motion_sensitivity.png.");

// import-aris.
DEFINE_string(input, "", "The .aris recording to import.");
DEFINE_int32(range_bins, 0,
             "Resample each beam to this many range bins over the same range "
             "window (e.g. 512); 0 = one bin per ARIS sample.");
DEFINE_string(frames, "",
              "Half-open range a:b of frame positions to import (a: or :b "
              "allowed); empty = every complete frame.");
DEFINE_string(poses, "",
              "TUM trajectory (timestamp tx ty tz qx qy qz qw, seconds) of the "
              "sonar, matched to FrameTime by nearest timestamp; empty = "
              "identity placeholder poses.");
DEFINE_double(pose_tolerance_s, 0.05,
              "Largest |FrameTime - pose timestamp| accepted by --poses [s].");
DEFINE_string(beam_table, "",
              "Beam table CSV (beam,center_deg,left_deg,right_deg); empty = "
              "the built-in Sound Metrics table for the beam count.");
DEFINE_double(elevation_aperture_deg, 0.0,
              "Elevation aperture [deg]; 0 = the model's (14 for ARIS "
              "1200/1800/3000 with the standard lens).");
DEFINE_int32(preview_width_px, 512,
             "Width of the fan-shaped preview/NAME.png pictures; 0 = none.");

// --model: taken by import-aris (the ARIS model) and infer (the network file);
// gflags has one namespace, so it is one flag.
DEFINE_string(model, "",
              "import-aris: the ARIS model (1200, 1800, 3000); empty = from "
              "the PingMode's beam count, checked against the recording. "
              "infer: the network file written by fls3d distill.");

// distill (LibTorch builds only).
#ifdef FLS3D_WITH_TORCH
DEFINE_string(
    labels, "",
    "Label folders of fls3d label (--output there), comma-separated.");
DEFINE_int32(epochs, 40, "Supervised epochs on the labels (>= 0).");
DEFINE_int32(finetune_epochs, 0,
             "Self-supervised epochs after distillation, with the paper's "
             "loss (Eq. 15-17, beta 0.3, lambda_r 2, lambda_s 1) (>= 0).");
DEFINE_int32(batch_size, 4, "Frames per optimizer step (>= 1).");
DEFINE_double(learning_rate, 2e-3, "Adam step size while distilling (> 0).");
DEFINE_double(finetune_learning_rate, 2e-4,
              "Adam step size while fine-tuning (> 0).");
DEFINE_double(val_fraction, 0.1,
              "Share of frames held out for validation, every k-th frame "
              "([0, 0.5]).");
DEFINE_int32(base_channels, 8, "Channels of the network's finest level.");
DEFINE_int32(levels, 4, "Resolution levels of the U-Net.");
DEFINE_string(inputs, "triplet",
              "What the network sees: 'image' = the target image alone (the "
              "paper's EAE-Net); 'triplet' = also the photometric cost "
              "volume of the triplet's sources (the parallax the solver "
              "uses).");
DEFINE_int32(hypotheses, 8,
             "Elevation hypotheses of the cost volume (--inputs triplet).");
DEFINE_int32(input_stride, 2,
             "The network runs at 1/stride of the image resolution (1, 2, "
             "4); its output is upsampled bilinearly.");
DEFINE_uint64(train_seed, 1,
              "Seed of the initial weights and the batch order.");
DEFINE_int32(max_epochs_this_run, 0,
             "Stop after this many epochs and keep the checkpoint to resume "
             "(0 = run to the end); for time-limited jobs.");
#endif  // FLS3D_WITH_TORCH
