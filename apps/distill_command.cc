// fls3d distill: trains the optional LibTorch network (distill/) on the
// pseudo-labels of one or more `fls3d label` folders, optionally fine-tunes
// it self-supervised on their triplets, and writes a TorchScript model.
#include <gflags/gflags.h>

#include <iostream>

#include "apps/command.h"
#include "apps/flag_options.h"
#include "apps/flags.h"
#include "distill/distill_trainer.h"
#include "distill/label_set.h"

namespace fls3d {
namespace {

constexpr char kName[] = "distill";

}  // namespace

int RunDistill(int /*argc*/, char** /*argv*/) {
  DistillOptions options;
  LabelSetOptions set_options;
  std::string error;
  if (!DistillOptionsFromFlags(&options, &set_options, &error)) {
    return ReportError(kName, error);
  }
  const int threads = ThreadsFromFlags();
  torch::set_num_threads(threads);
  LabelSet set;
  if (!LoadLabelSet(SplitFlagList(FLAGS_labels), set_options, &set, &error)) {
    return ReportError(kName, error);
  }
  std::cerr << "[distill] " << set.frames.size() << " frames of "
            << set.num_rows_read << " manifest rows (" << set.num_left_out
            << " degenerate, unconverged or failed left out), "
            << set.sonar.num_range_bins << " x " << set.sonar.num_beams << ", "
            << threads << " threads\n";
  DistillSummary summary;
  if (!RunDistillation(options, set, FLAGS_output, &summary, &error)) {
    return ReportError(kName, error);
  }
  const int total = options.epochs + options.finetune_epochs;
  if (static_cast<int>(summary.history.size()) < total) {
    std::cout << "fls3d distill: stopped after epoch " << summary.history.size()
              << " of " << total
              << "; run the same command again to resume from " << FLAGS_output
              << ".ckpt\n";
    return 0;
  }
  const EpochRecord& best = summary.history[summary.best_epoch - 1];
  std::cout << "fls3d distill: wrote " << FLAGS_output << " (epoch "
            << summary.best_epoch << " of " << total << ", "
            << summary.num_train_frames << " training and "
            << summary.num_val_frames << " validation frames";
  if (best.val_mae_label_rad >= 0) {
    std::cout << ", validation MAE " << best.val_mae_label_rad
              << " rad vs labels";
  }
  if (best.val_mae_truth_rad >= 0) {
    std::cout << ", " << best.val_mae_truth_rad << " rad vs ground truth";
  }
  std::cout << "); history in " << FLAGS_output << ".history.csv\n";
  return 0;
}

}  // namespace fls3d
