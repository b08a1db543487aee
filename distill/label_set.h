// The training data of `fls3d distill`: the frames of one or more
// `fls3d label` folders, with the triplets they were solved from, as
// tensors in memory.
//
// A label folder names its sequence (label_run.json `dataset`); each usable
// manifest row (status `ok` with a non-empty training mask) becomes one
// frame: the target image, the pseudo-label, its confidence weight, and for
// self-supervised fine-tuning the target's signal mask, both source images
// and their motions (FORMAT.md). Frames whose triplet is degenerate, did not
// converge or failed are counted and left out: they hold nothing to learn.
//
// Confidence weights (a Laplace likelihood whose scale is the label's σ):
// w = clamp(σ_ref / max(σ, floor σ_ref), 0, max_weight) on the training mask,
// 0 elsewhere, where σ_ref is the median σ of all training pixels of the set,
// so that weights are about 1 on typical pixels.
#ifndef FLS3D_DISTILL_LABEL_SET_H_
#define FLS3D_DISTILL_LABEL_SET_H_

#include <torch/torch.h>

#include <string>
#include <vector>

#include "solver/sonar_model.h"

namespace fls3d {

struct LabelSetOptions {
  double sigma_floor_fraction = 0.1;  // floor of σ as a fraction of σ_ref, > 0
  double max_weight = 10.0;           // cap of the confidence weight, >= 1
  // The sequence folder the labels were made from; empty = the one each label
  // folder's label_run.json names.
  std::string dataset;

  bool Check(std::string* error) const;
};

struct DistillFrame {
  std::string name;            // target frame NAME
  std::string label_folder;    // where its labels came from
  torch::Tensor image;         // (1, H, W) target intensities in [0, 1]
  torch::Tensor label;         // (1, H, W) pseudo-label [rad], 0 where none
  torch::Tensor weight;        // (1, H, W) confidence weight, 0 off the mask
  torch::Tensor signal_mask;   // (1, H, W) 0/1: the target's signal pixels
  torch::Tensor truth;         // (1, H, W) ground truth [rad], 0 where none
  torch::Tensor truth_mask;    // (1, H, W) 0/1 where ground truth exists
  torch::Tensor sources;       // (S, 1, H, W) the source images
  torch::Tensor rotations;     // (S, 3, 3) source_from_target
  torch::Tensor translations;  // (S, 3) [m]
};

struct LabelSet {
  SonarGeometry sonar;
  std::vector<DistillFrame> frames;
  double sigma_ref_rad = 0.0;  // median σ of the training pixels
  int num_rows_read = 0;       // manifest rows of every folder
  int num_left_out = 0;        // degenerate, not converged, failed, no pixels
  bool has_truth = false;      // every frame has ground truth
};

// Reads every folder of `label_folders`. Errors name the file and field: a
// missing manifest, unreadable label files, a sequence whose sonar.json
// differs between folders, no usable frame at all.
bool LoadLabelSet(const std::vector<std::string>& label_folders,
                  const LabelSetOptions& options, LabelSet* set,
                  std::string* error);

// Indices of the validation frames: every k-th frame (k = round(1 /
// fraction)), the last of each run of k, so that the split is deterministic
// and spread over the sequence; none when fraction is 0 or there are fewer
// than two frames.
std::vector<int> ValidationFrames(int num_frames, double fraction);

}  // namespace fls3d

#endif  // FLS3D_DISTILL_LABEL_SET_H_
