// Training the distilled network (`fls3d distill`): first on the solver's
// pseudo-labels with a confidence-weighted L1 (label_set.h's weights), then
// optionally self-supervised on the triplets with the paper's loss (Eq. 15-17,
// the same warp and photometric terms as the solver, through LibTorch's
// differentiable grid_sample).
//
// Every epoch ends with a checkpoint in MODEL.ckpt/ (the network, the
// optimizer state and state.json, written atomically, state.json last), so a
// killed run started again with the same options resumes after the last
// finished epoch and trains exactly as an uninterrupted run would (batches
// are shuffled from the seed and the epoch). The validation MAE of every
// epoch (against the pseudo-labels, and the ground truth where the sequence
// has it) is kept in MODEL.history.csv; MODEL is the network of the epoch
// with the lowest validation label MAE (the training loss when no frame is
// held out).
#ifndef FLS3D_DISTILL_DISTILL_TRAINER_H_
#define FLS3D_DISTILL_DISTILL_TRAINER_H_

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "distill/distill_state.h"
#include "distill/eae_net.h"
#include "distill/label_set.h"
#include "distill/self_supervised_loss.h"

namespace fls3d {

struct DistillOptions {
  EaeNetOptions net;
  int epochs = 40;              // supervised epochs on the labels, >= 0
  int batch_size = 4;           // frames per step, >= 1
  double learning_rate = 2e-3;  // Adam, > 0
  double val_fraction = 0.1;    // held-out frames, [0, 0.5]
  int finetune_epochs = 0;      // self-supervised epochs after, >= 0
  double finetune_learning_rate = 2e-4;  // Adam, > 0
  SelfSupervisedLossOptions loss;        // for fine-tuning
  uint64_t seed = 1;                     // weights and batch order
  // Stop after this many epochs of this run (0 = none), leaving the
  // checkpoint to resume from: for time-limited jobs. Not part of the
  // run's fingerprint.
  int max_epochs_this_run = 0;

  // Progress: on a terminal one line redrawn per batch, otherwise a line per
  // epoch (null = silent).
  std::ostream* progress = nullptr;
  bool progress_terminal = false;

  bool Check(std::string* error) const;
};

struct DistillSummary {
  std::vector<EpochRecord> history;  // every finished epoch, resumed ones too
  int resumed_epochs = 0;            // found finished in the checkpoint
  int best_epoch = 0;
  int num_train_frames = 0;
  int num_val_frames = 0;
  double seconds = 0.0;  // this run's training time
};

// Trains on `set` and writes `model_path` (atomically) with its checkpoint
// folder and history. False, with a message, on bad options, a checkpoint made
// with other options or data, or a failed write.
bool RunDistillation(const DistillOptions& options, const LabelSet& set,
                     const std::string& model_path, DistillSummary* summary,
                     std::string* error);

}  // namespace fls3d

#endif  // FLS3D_DISTILL_DISTILL_TRAINER_H_
