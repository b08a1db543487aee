// fls3d distill: trains the optional LibTorch network (distill/) on the
// pseudo-labels of one or more `fls3d label` folders, optionally fine-tunes
// it self-supervised on their triplets, and writes a TorchScript model.
#include <gflags/gflags.h>
#include <unistd.h>

#include <iostream>
#include <sstream>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/frame_solution.h"
#include "distill/distill_trainer.h"
#include "distill/label_set.h"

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

namespace fls3d {
namespace {

constexpr char kName[] = "distill";

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

}  // namespace

int RunDistill(int /*argc*/, char** /*argv*/) {
  if (FLAGS_labels.empty()) return ReportError(kName, "--labels is required");
  if (FLAGS_output.empty()) {
    return ReportError(kName, "--output (the model file) is required");
  }
  if (FLAGS_threads < 0) {
    return ReportError(kName,
                       "flag --threads = " + std::to_string(FLAGS_threads) +
                           " must be >= 0 (0 = one per core)");
  }
  DistillOptions options;
  options.net.base_channels = FLAGS_base_channels;
  options.net.levels = FLAGS_levels;
  options.net.hypotheses = FLAGS_hypotheses;
  options.net.input_stride = FLAGS_input_stride;
  if (FLAGS_inputs == "image") {
    options.net.num_sources = 0;
  } else if (FLAGS_inputs == "triplet") {
    options.net.num_sources = 2;
  } else {
    return ReportError(kName, "flag --inputs = '" + FLAGS_inputs +
                                  "' is neither 'image' nor 'triplet'");
  }
  options.net.seed = FLAGS_train_seed;
  options.epochs = FLAGS_epochs;
  options.finetune_epochs = FLAGS_finetune_epochs;
  options.batch_size = FLAGS_batch_size;
  options.learning_rate = FLAGS_learning_rate;
  options.finetune_learning_rate = FLAGS_finetune_learning_rate;
  options.val_fraction = FLAGS_val_fraction;
  options.seed = FLAGS_train_seed;
  options.max_epochs_this_run = FLAGS_max_epochs_this_run;
  options.progress = &std::cerr;
  options.progress_terminal = isatty(STDERR_FILENO) != 0;
  std::string error;
  if (!options.Check(&error)) return ReportError(kName, "flag --" + error);
  LabelSetOptions set_options;
  set_options.dataset = FLAGS_dataset;

  const int threads = ThreadsFromFlag(FLAGS_threads);
  torch::set_num_threads(threads);
  LabelSet set;
  if (!LoadLabelSet(SplitCommas(FLAGS_labels), set_options, &set, &error)) {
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
