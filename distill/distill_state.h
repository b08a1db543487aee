// The bookkeeping files of `fls3d distill` (the network files themselves are
// TorchScript archives, written by distill/):
//   MODEL.ckpt/state.json  what the checkpoint holds: the run's fingerprint
//                          (options and data), finished epochs, best epoch,
//                          the optimizer's phase and every epoch's record;
//   MODEL.history.csv      epoch,phase,train_loss,val_mae_label_rad,
//                          val_mae_truth_rad,seconds (empty = unknown).
#ifndef FLS3D_DISTILL_DISTILL_STATE_H_
#define FLS3D_DISTILL_DISTILL_STATE_H_

#include <string>
#include <vector>

namespace fls3d {

struct EpochRecord {
  int epoch = 0;                    // 1-based, over both phases
  std::string phase;                // "distill" or "finetune"
  double train_loss = 0.0;          // mean over the epoch's batches
  double val_mae_label_rad = -1.0;  // < 0 = no validation frame
  double val_mae_truth_rad = -1.0;  // < 0 = no ground truth
  double seconds = 0.0;
};

struct DistillState {
  std::string fingerprint;  // options and frames the run was started with
  int epochs_done = 0;
  int best_epoch = 0;           // 0 = none yet
  double best_score = 0.0;      // the best epoch's selection score
  std::string optimizer_phase;  // phase of the saved optimizer state
  std::vector<EpochRecord> history;
};

bool WriteDistillState(const std::string& path, const DistillState& state,
                       std::string* error);
// Errors name the file and the field (bad JSON, missing or mistyped key).
bool ReadDistillState(const std::string& path, DistillState* state,
                      std::string* error);

std::string DistillHistoryCsv(const std::vector<EpochRecord>& history);
bool WriteDistillHistory(const std::string& path,
                         const std::vector<EpochRecord>& history,
                         std::string* error);

}  // namespace fls3d

#endif  // FLS3D_DISTILL_DISTILL_STATE_H_
