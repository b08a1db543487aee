// Recipe -> sequence folder (FORMAT.md) of simulated triplets.
//
// For triplet i of a split: terrain = split.terrain_seeds[i % n] (so splits
// never share a terrain, and the same seed gives the same terrain in every
// recipe); a target pose drawn uniformly over the terrain (pose_margin_m from
// its edges, heading uniform, at mount height above the seabed under the
// middle of the imaged range); two independent motions δ_prev, δ_next from
// motions[i % m] (motion_sampler.h: world_from_source = world_from_target δ).
// Frames are named I_prev, I, I_next (I = 6-digit index) and listed in that
// order in frames.csv; triplets.csv lists (I, I_prev, I_next).
//
// Written per frame NAME (beyond FORMAT.md's images/, masks/, elevation/;
// datasets/README.md documents them):
//   masks/NAME.png             noise-free intensity > mask_threshold
//   elevation_spread/NAME.npy  <f4, energy-weighted std of hit elevations [rad]
//   hits/NAME.npy              <f4, number of ray/segment contributions
//   preview/NAME.png           fan-shaped picture for people
//   surface/NAME.ply           triplet targets only: the dense ground-truth
//                              surface of eval (datasets/sensed_surface.h)
// sonar.json, frames.csv and triplets.csv are written last, so an interrupted
// run never looks like a complete sequence.
//
// Navigation noise (GenerateOptions::pose_noise_*, issue 16): the frames are
// rendered from their true poses, and frames.csv holds each pose perturbed
// on the right, world_from_sonar Exp(ω, δt), ω and δt per axis Gaussian
// (σ_rot, σ_trans) in the frame's own axes, seeded from the triplet's seed;
// its navigation σ columns (frames_csv.h) say σ. Every frame is perturbed,
// so each source_from_target errs by about √2 σ per axis. The true poses go
// to frames_true.csv (same format, no σ columns), for eval and benchmarks.
#ifndef FLS3D_DATASETS_DATASET_GENERATOR_H_
#define FLS3D_DATASETS_DATASET_GENERATOR_H_

#include <string>

#include "datasets/recipe.h"

namespace fls3d {

// With navigation noise, the true poses (dataset_generator.h above).
constexpr char kTrueFramesFile[] = "frames_true.csv";

struct GenerateOptions {
  std::string split = "test";  // "train", "val" or "test"
  bool table1_size = false;    // use the split's table1_triplets
  int triplets = 0;            // > 0 overrides the split's size
  int num_threads = 0;         // 0 = all cores; output does not depend on it
  // Navigation noise of frames.csv, per axis σ (both 0 = exact poses, or
  // both > 0; at most frames_csv.h's bounds).
  double pose_noise_rot_deg = 0.0;
  double pose_noise_trans_m = 0.0;

  bool Check(std::string* error) const;
};

struct GenerateSummary {
  int triplets = 0;
  int frames = 0;
  double seconds = 0.0;
  double signal_fraction = 0.0;         // mask pixels / all pixels
  double non_bijective_fraction = 0.0;  // signal pixels with spread > 0.5°
};

// Writes the split into `output_dir` (created; must not already hold a
// sequence). False with a message naming the file and field on error.
bool GenerateSequence(const Recipe& recipe, const GenerateOptions& options,
                      const std::string& output_dir, GenerateSummary* summary,
                      std::string* error);

}  // namespace fls3d

#endif  // FLS3D_DATASETS_DATASET_GENERATOR_H_
