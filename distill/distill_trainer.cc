#include "distill/distill_trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>

#include "distill/torch_warp.h"
#include "io/atomic_file.h"
#include "util/progress.h"
#include "util/timer.h"

namespace fls3d {
namespace {

constexpr char kDistill[] = "distill";
constexpr char kFinetune[] = "finetune";

// What a checkpoint must have been made with to be resumed.
std::string Fingerprint(const DistillOptions& o, const LabelSet& set) {
  std::ostringstream s;
  s.precision(17);
  s << "net " << o.net.base_channels << " " << o.net.levels << " "
    << o.net.num_sources << " " << o.net.hypotheses << " " << o.net.input_stride
    << " " << o.net.seed << "; epochs " << o.epochs << " batch " << o.batch_size
    << " lr " << o.learning_rate << " val " << o.val_fraction << " finetune "
    << o.finetune_epochs << " lr " << o.finetune_learning_rate << " loss "
    << o.loss.beta << " " << o.loss.lambda_r << " " << o.loss.lambda_s
    << " seed " << o.seed << "; sonar " << set.sonar.num_range_bins << "x"
    << set.sonar.num_beams << "; frames";
  for (const DistillFrame& f : set.frames) {
    s << " " << f.label_folder << "/" << f.name;
  }
  std::ostringstream hex;
  hex << std::hex << std::hash<std::string>()(s.str());
  return hex.str();
}

torch::Tensor Stack(const LabelSet& set, const std::vector<int>& frames,
                    torch::Tensor DistillFrame::*field) {
  std::vector<torch::Tensor> parts;
  for (int i : frames) parts.push_back(set.frames[i].*field);
  return torch::stack(parts);
}

// The batch's prediction from its stacked `images`, alone or with their
// triplets.
torch::Tensor Predict(const LabelSet& set, const std::vector<int>& frames,
                      const torch::Tensor& images, torch::jit::Module& net) {
  if (net.attr("num_sources").toInt() == 0) return RunEaeNet(net, images);
  return RunEaeNet(net, images,
                   Stack(set, frames, &DistillFrame::sources).squeeze(2),
                   Stack(set, frames, &DistillFrame::rotations),
                   Stack(set, frames, &DistillFrame::translations));
}

bool SaveOptimizer(torch::optim::Adam& adam, const std::string& path,
                   std::string* error) {
  std::ostringstream bytes;
  torch::serialize::OutputArchive archive;
  adam.save(archive);
  archive.save_to(bytes);
  return WriteFileAtomically(path, bytes.str(), error);
}

bool LoadOptimizer(const std::string& path, torch::optim::Adam* adam,
                   std::string* error) {
  std::string bytes;
  if (!ReadFileToString(path, &bytes, error)) return false;
  std::istringstream in(bytes);
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(in);
    adam->load(archive);
  } catch (const std::exception& e) {
    std::string what = e.what();
    *error = path + ": unreadable optimizer state (" +
             what.substr(0, what.find('\n')) + ")";
    return false;
  }
  return true;
}

bool CopyFile(const std::string& from, const std::string& to,
              std::string* error) {
  std::string bytes;
  return ReadFileToString(from, &bytes, error) &&
         WriteFileAtomically(to, bytes, error);
}

// The training loss of one batch.
torch::Tensor BatchLoss(const DistillOptions& options, const LabelSet& set,
                        const TorchSonarWarp& warp, torch::jit::Module& net,
                        const std::vector<int>& batch, bool finetune) {
  const torch::Tensor images = Stack(set, batch, &DistillFrame::image);
  const torch::Tensor prediction = Predict(set, batch, images, net);
  if (!finetune) {
    const torch::Tensor labels = Stack(set, batch, &DistillFrame::label);
    const torch::Tensor weights = Stack(set, batch, &DistillFrame::weight);
    return (weights * (prediction - labels).abs()).sum() /
           weights.sum().clamp_min(1e-12);
  }
  const torch::Tensor masks = Stack(set, batch, &DistillFrame::signal_mask);
  const torch::Tensor sources = Stack(set, batch, &DistillFrame::sources);
  const torch::Tensor rotations = Stack(set, batch, &DistillFrame::rotations);
  const torch::Tensor translations =
      Stack(set, batch, &DistillFrame::translations);
  std::vector<TorchWarpResult> warped;
  for (int64_t s = 0; s < sources.size(1); ++s) {
    warped.push_back(warp.Warp(prediction, sources.select(1, s),
                               rotations.select(1, s),
                               translations.select(1, s)));
  }
  const double bound = DegToRad(set.sonar.elevation_aperture_deg) / 2.0;
  return SelfSupervisedLoss(images, masks, warped, prediction, bound,
                            options.loss)
      .total;
}

// Validation MAE against the labels and the truth, over `frames`.
void Validate(const LabelSet& set, torch::jit::Module& net,
              const std::vector<int>& frames, int batch_size,
              EpochRecord* record) {
  if (frames.empty()) return;
  torch::NoGradGuard no_grad;
  double label_sum = 0.0, label_count = 0.0, truth_sum = 0.0, truth_count = 0.0;
  for (size_t b = 0; b < frames.size(); b += batch_size) {
    const std::vector<int> batch(
        frames.begin() + b,
        frames.begin() + std::min(frames.size(), b + batch_size));
    const torch::Tensor prediction =
        Predict(set, batch, Stack(set, batch, &DistillFrame::image), net);
    const torch::Tensor label_mask =
        (Stack(set, batch, &DistillFrame::weight) > 0).to(torch::kFloat32);
    label_sum += (label_mask *
                  (prediction - Stack(set, batch, &DistillFrame::label)).abs())
                     .sum()
                     .item<double>();
    label_count += label_mask.sum().item<double>();
    if (set.has_truth) {
      const torch::Tensor truth_mask =
          Stack(set, batch, &DistillFrame::truth_mask);
      truth_sum +=
          (truth_mask *
           (prediction - Stack(set, batch, &DistillFrame::truth)).abs())
              .sum()
              .item<double>();
      truth_count += truth_mask.sum().item<double>();
    }
  }
  if (label_count > 0) record->val_mae_label_rad = label_sum / label_count;
  if (truth_count > 0) record->val_mae_truth_rad = truth_sum / truth_count;
}

std::string EpochLine(const EpochRecord& r, int total, double eta_s) {
  std::ostringstream s;
  s.precision(4);
  s << "[distill] epoch " << r.epoch << "/" << total << " " << r.phase
    << ": loss " << r.train_loss;
  if (r.val_mae_label_rad >= 0) {
    s << ", val MAE " << r.val_mae_label_rad << " rad vs labels";
  }
  if (r.val_mae_truth_rad >= 0) {
    s << ", " << r.val_mae_truth_rad << " rad vs truth";
  }
  s << ", " << FormatDuration(r.seconds) << ", ETA " << FormatDuration(eta_s);
  return s.str();
}

}  // namespace

bool DistillOptions::Check(std::string* error) const {
  if (!net.Check(error)) return false;
  if (epochs < 0) {
    *error = "epochs = " + std::to_string(epochs) + " must be >= 0";
    return false;
  }
  if (finetune_epochs < 0) {
    *error = "finetune_epochs = " + std::to_string(finetune_epochs) +
             " must be >= 0";
    return false;
  }
  if (epochs + finetune_epochs < 1) {
    *error = "epochs + finetune_epochs must be >= 1";
    return false;
  }
  if (batch_size < 1) {
    *error = "batch_size = " + std::to_string(batch_size) + " must be >= 1";
    return false;
  }
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) {
    *error =
        "learning_rate = " + std::to_string(learning_rate) + " must be > 0";
    return false;
  }
  if (!(finetune_learning_rate > 0.0) ||
      !std::isfinite(finetune_learning_rate)) {
    *error =
        "finetune_learning_rate = " + std::to_string(finetune_learning_rate) +
        " must be > 0";
    return false;
  }
  if (!(val_fraction >= 0.0 && val_fraction <= 0.5)) {
    *error = "val_fraction = " + std::to_string(val_fraction) +
             " is outside [0, 0.5]";
    return false;
  }
  if (max_epochs_this_run < 0) {
    *error = "max_epochs_this_run = " + std::to_string(max_epochs_this_run) +
             " must be >= 0";
    return false;
  }
  return loss.Check(error);
}

bool RunDistillation(const DistillOptions& options, const LabelSet& set,
                     const std::string& model_path, DistillSummary* summary,
                     std::string* error) {
  if (!options.Check(error)) return false;
  *summary = DistillSummary();
  PrepareTorchRuntime();
  const auto start = std::chrono::steady_clock::now();
  const int num_frames = static_cast<int>(set.frames.size());
  const std::vector<int> val =
      ValidationFrames(num_frames, options.val_fraction);
  std::vector<int> train;
  for (int i = 0; i < num_frames; ++i) {
    if (!std::binary_search(val.begin(), val.end(), i)) train.push_back(i);
  }
  if (train.empty()) {
    *error = "no training frame left after holding out validation frames";
    return false;
  }
  for (const DistillFrame& f : set.frames) {
    if (f.sources.size(0) != set.frames[0].sources.size(0)) {
      *error = "frame " + f.name + " has " + std::to_string(f.sources.size(0)) +
               " sources, frame " + set.frames[0].name + " has " +
               std::to_string(set.frames[0].sources.size(0));
      return false;
    }
  }
  if (options.net.num_sources > 0 &&
      set.frames[0].sources.size(0) != options.net.num_sources) {
    *error = "net.num_sources = " + std::to_string(options.net.num_sources) +
             " but the frames' triplets have " +
             std::to_string(set.frames[0].sources.size(0)) + " sources";
    return false;
  }
  summary->num_train_frames = static_cast<int>(train.size());
  summary->num_val_frames = static_cast<int>(val.size());

  const std::string checkpoint = model_path + ".ckpt";
  const std::string state_path = JoinPath(checkpoint, "state.json");
  const std::string net_path = JoinPath(checkpoint, "net.pt");
  const std::string best_path = JoinPath(checkpoint, "best.pt");
  const std::string optimizer_path = JoinPath(checkpoint, "optimizer.pt");
  if (!MakeDirectories(checkpoint, error)) return false;

  DistillState state;
  state.fingerprint = Fingerprint(options, set);
  torch::jit::Module net;
  if (std::filesystem::exists(state_path)) {
    DistillState saved;
    if (!ReadDistillState(state_path, &saved, error)) return false;
    if (saved.fingerprint != state.fingerprint) {
      *error = checkpoint +
               ": made with other options or frames; remove it or choose "
               "another --output";
      return false;
    }
    state = saved;
    EaeNetInfo info;
    if (!LoadEaeNet(net_path, &net, &info, error)) return false;
    summary->resumed_epochs = state.epochs_done;
  } else {
    net = BuildEaeNet(options.net, set.sonar);
    // Start at the labels' weighted mean elevation.
    double sum = 0.0, weight = 0.0;
    for (int i : train) {
      sum += (set.frames[i].weight * set.frames[i].label).sum().item<double>();
      weight += set.frames[i].weight.sum().item<double>();
    }
    if (weight > 0) SetOutputElevation(&net, sum / weight);
  }
  net.train();
  std::vector<torch::Tensor> parameters = NetParameters(net);
  const TorchSonarWarp warp{SonarModel(set.sonar)};
  const int total = options.epochs + options.finetune_epochs;

  std::unique_ptr<torch::optim::Adam> adam;
  std::string adam_phase;
  int epochs_this_run = 0;
  for (int epoch = state.epochs_done + 1; epoch <= total; ++epoch) {
    if (options.max_epochs_this_run > 0 &&
        epochs_this_run >= options.max_epochs_this_run) {
      break;
    }
    const auto epoch_start = std::chrono::steady_clock::now();
    const bool finetune = epoch > options.epochs;
    const std::string phase = finetune ? kFinetune : kDistill;
    if (adam_phase != phase) {
      adam = std::make_unique<torch::optim::Adam>(
          parameters,
          torch::optim::AdamOptions(finetune ? options.finetune_learning_rate
                                             : options.learning_rate));
      // A resumed run continues the saved optimizer of the same phase.
      if (adam_phase.empty() && state.optimizer_phase == phase &&
          std::filesystem::exists(optimizer_path) &&
          !LoadOptimizer(optimizer_path, adam.get(), error)) {
        return false;
      }
      adam_phase = phase;
    }
    // Cosine decay within each phase, from the phase's rate to 5% of it.
    {
      const int first = finetune ? options.epochs + 1 : 1;
      const int count = finetune ? options.finetune_epochs : options.epochs;
      const double progress =
          count > 1 ? static_cast<double>(epoch - first) / (count - 1) : 0.0;
      const double base =
          finetune ? options.finetune_learning_rate : options.learning_rate;
      const double rate =
          base * (0.05 + 0.95 * 0.5 * (1.0 + std::cos(M_PI * progress)));
      for (torch::optim::OptimizerParamGroup& group : adam->param_groups()) {
        static_cast<torch::optim::AdamOptions&>(group.options()).lr(rate);
      }
    }
    std::vector<int> order = train;
    std::mt19937_64 rng(options.seed * 1000003ULL + epoch);
    std::shuffle(order.begin(), order.end(), rng);
    double loss_sum = 0.0;
    int num_batches = 0;
    const int batches_per_epoch =
        (static_cast<int>(order.size()) + options.batch_size - 1) /
        options.batch_size;
    for (size_t b = 0; b < order.size(); b += options.batch_size) {
      const std::vector<int> batch(
          order.begin() + b,
          order.begin() + std::min(order.size(), b + options.batch_size));
      const torch::Tensor loss =
          BatchLoss(options, set, warp, net, batch, finetune);
      adam->zero_grad();
      loss.backward();
      adam->step();
      loss_sum += loss.item<double>();
      ++num_batches;
      if (options.progress != nullptr && options.progress_terminal) {
        const double elapsed = SecondsSince(epoch_start);
        *options.progress << "\r[distill] epoch " << epoch << "/" << total
                          << " " << phase << ", batch " << num_batches << "/"
                          << batches_per_epoch << ", "
                          << FormatDuration(elapsed) << "   " << std::flush;
      }
    }
    EpochRecord record;
    record.epoch = epoch;
    record.phase = phase;
    record.train_loss = loss_sum / std::max(num_batches, 1);
    net.eval();
    Validate(set, net, val, options.batch_size, &record);
    net.train();
    record.seconds = SecondsSince(epoch_start);
    const double score =
        val.empty() ? record.train_loss : record.val_mae_label_rad;
    state.history.push_back(record);
    state.epochs_done = epoch;
    if (state.best_epoch == 0 || score < state.best_score) {
      state.best_epoch = epoch;
      state.best_score = score;
      if (!SaveEaeNet(net, best_path, error)) return false;
    }
    state.optimizer_phase = phase;
    if (!SaveEaeNet(net, net_path, error) ||
        !SaveOptimizer(*adam, optimizer_path, error) ||
        !WriteDistillHistory(model_path + ".history.csv", state.history,
                             error) ||
        !WriteDistillState(state_path, state, error)) {
      return false;
    }
    ++epochs_this_run;
    if (options.progress != nullptr) {
      const double eta = record.seconds * (total - epoch);
      if (options.progress_terminal) *options.progress << "\r";
      *options.progress << EpochLine(record, total, eta) << "\n" << std::flush;
    }
  }
  summary->history = state.history;
  summary->best_epoch = state.best_epoch;
  summary->seconds = SecondsSince(start);
  if (state.epochs_done == total) {
    return CopyFile(best_path, model_path, error);
  }
  return true;
}

}  // namespace fls3d
