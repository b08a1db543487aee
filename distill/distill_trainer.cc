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
#include "util/check_error.h"
#include "util/fnv1a.h"
#include "util/progress.h"
#include "util/timer.h"

namespace fls3d {
namespace {

using check::Fail;
using check::Num;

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
  // FNV-1a, not std::hash: the fingerprint is written into the checkpoint's
  // state and must read the same on another platform or build.
  Fnv1a hash;
  hash.Add(s.str());
  return hash.Hex();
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

// The checkpoint's files, MODEL.ckpt/...
struct CheckpointPaths {
  explicit CheckpointPaths(const std::string& model_path)
      : folder(model_path + ".ckpt"),
        state(JoinPath(folder, "state.json")),
        net(JoinPath(folder, "net.pt")),
        best(JoinPath(folder, "best.pt")),
        optimizer(JoinPath(folder, "optimizer.pt")) {}
  std::string folder, state, net, best, optimizer;
};

// The held-out validation frames and the training frames (the rest); false
// when none is left to train on, or the frames' triplets do not fit the net.
bool SplitFrames(const DistillOptions& options, const LabelSet& set,
                 std::vector<int>* train, std::vector<int>* val,
                 std::string* error) {
  const int num_frames = static_cast<int>(set.frames.size());
  *val = ValidationFrames(num_frames, options.val_fraction);
  train->clear();
  for (int i = 0; i < num_frames; ++i) {
    if (!std::binary_search(val->begin(), val->end(), i)) train->push_back(i);
  }
  if (train->empty()) {
    return Fail(error,
                "no training frame left after holding out validation frames");
  }
  const int64_t sources = set.frames[0].sources.size(0);
  for (const DistillFrame& f : set.frames) {
    if (f.sources.size(0) != sources) {
      return Fail(error, "frame " + f.name + " has " +
                             std::to_string(f.sources.size(0)) +
                             " sources, frame " + set.frames[0].name + " has " +
                             std::to_string(sources));
    }
  }
  if (options.net.num_sources > 0 && sources != options.net.num_sources) {
    return Fail(
        error, "net.num_sources = " + std::to_string(options.net.num_sources) +
                   " but the frames' triplets have " + std::to_string(sources) +
                   " sources");
  }
  return true;
}

// Resumes the checkpoint (made with the same options and frames) or starts a
// new network at the labels' weighted mean elevation.
bool StartOrResume(const DistillOptions& options, const LabelSet& set,
                   const std::vector<int>& train, const CheckpointPaths& paths,
                   DistillState* state, torch::jit::Module* net,
                   std::string* error) {
  *state = DistillState();
  state->fingerprint = Fingerprint(options, set);
  if (std::filesystem::exists(paths.state)) {
    DistillState saved;
    if (!ReadDistillState(paths.state, &saved, error)) return false;
    if (saved.fingerprint != state->fingerprint) {
      return Fail(error, paths.folder +
                             ": made with other options or frames; remove it "
                             "or choose another --output");
    }
    *state = saved;
    EaeNetInfo info;
    return LoadEaeNet(paths.net, net, &info, error);
  }
  *net = BuildEaeNet(options.net, set.sonar);
  double sum = 0.0, weight = 0.0;
  for (int i : train) {
    sum += (set.frames[i].weight * set.frames[i].label).sum().item<double>();
    weight += set.frames[i].weight.sum().item<double>();
  }
  if (weight > 0) SetOutputElevation(net, sum / weight);
  return true;
}

// The training state across epochs of one run.
struct Trainer {
  Trainer(const DistillOptions& o, const LabelSet& s)
      : options(o), set(s), warp(SonarModel(s.sonar)) {}
  const DistillOptions& options;
  const LabelSet& set;
  const TorchSonarWarp warp;
  torch::jit::Module net;
  std::vector<torch::Tensor> parameters;
  std::unique_ptr<torch::optim::Adam> adam;
  std::string adam_phase;  // the phase `adam` was made for
  int total = 0;           // epochs of both phases
};

// A new Adam when the phase changes; the first one of a resumed run
// continues the saved optimizer of the same phase.
bool PhaseOptimizer(Trainer* t, const DistillState& state,
                    const CheckpointPaths& paths, bool finetune,
                    std::string* error) {
  const std::string phase = finetune ? kFinetune : kDistill;
  if (t->adam_phase == phase) return true;
  const DistillOptions& o = t->options;
  t->adam = std::make_unique<torch::optim::Adam>(
      t->parameters,
      torch::optim::AdamOptions(finetune ? o.finetune_learning_rate
                                         : o.learning_rate));
  if (t->adam_phase.empty() && state.optimizer_phase == phase &&
      std::filesystem::exists(paths.optimizer) &&
      !LoadOptimizer(paths.optimizer, t->adam.get(), error)) {
    return false;
  }
  t->adam_phase = phase;
  return true;
}

// Cosine decay within each phase, from the phase's rate to 5% of it.
void SetCosineRate(const DistillOptions& o, int epoch, bool finetune,
                   torch::optim::Adam* adam) {
  const int first = finetune ? o.epochs + 1 : 1;
  const int count = finetune ? o.finetune_epochs : o.epochs;
  const double progress =
      count > 1 ? static_cast<double>(epoch - first) / (count - 1) : 0.0;
  const double base = finetune ? o.finetune_learning_rate : o.learning_rate;
  const double rate =
      base * (0.05 + 0.95 * 0.5 * (1.0 + std::cos(M_PI * progress)));
  for (torch::optim::OptimizerParamGroup& group : adam->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(rate);
  }
}

// One pass over the training frames in the epoch's shuffled order; the mean
// batch loss.
double TrainEpoch(Trainer* t, const std::vector<int>& train, int epoch,
                  bool finetune,
                  std::chrono::steady_clock::time_point epoch_start) {
  const DistillOptions& o = t->options;
  std::vector<int> order = train;
  std::mt19937_64 rng(o.seed * 1000003ULL + epoch);
  std::shuffle(order.begin(), order.end(), rng);
  double loss_sum = 0.0;
  int num_batches = 0;
  const int batches_per_epoch =
      (static_cast<int>(order.size()) + o.batch_size - 1) / o.batch_size;
  for (size_t b = 0; b < order.size(); b += o.batch_size) {
    const std::vector<int> batch(
        order.begin() + b,
        order.begin() + std::min(order.size(), b + o.batch_size));
    const torch::Tensor loss =
        BatchLoss(o, t->set, t->warp, t->net, batch, finetune);
    t->adam->zero_grad();
    loss.backward();
    t->adam->step();
    loss_sum += loss.item<double>();
    ++num_batches;
    if (o.progress != nullptr && o.progress_terminal) {
      *o.progress << "\r[distill] epoch " << epoch << "/" << t->total << " "
                  << t->adam_phase << ", batch " << num_batches << "/"
                  << batches_per_epoch << ", "
                  << FormatDuration(SecondsSince(epoch_start)) << "   "
                  << std::flush;
    }
  }
  return loss_sum / std::max(num_batches, 1);
}

// Validates the epoch, keeps the best network, and writes the checkpoint
// (state.json last) and the history.
bool FinishEpoch(Trainer* t, const std::vector<int>& val, EpochRecord record,
                 std::chrono::steady_clock::time_point epoch_start,
                 const CheckpointPaths& paths, const std::string& model_path,
                 DistillState* state, std::string* error) {
  t->net.eval();
  Validate(t->set, t->net, val, t->options.batch_size, &record);
  t->net.train();
  record.seconds = SecondsSince(epoch_start);  // validation included
  const double score =
      val.empty() ? record.train_loss : record.val_mae_label_rad;
  state->history.push_back(record);
  state->epochs_done = record.epoch;
  if (state->best_epoch == 0 || score < state->best_score) {
    state->best_epoch = record.epoch;
    state->best_score = score;
    if (!SaveEaeNet(t->net, paths.best, error)) return false;
  }
  state->optimizer_phase = record.phase;
  return SaveEaeNet(t->net, paths.net, error) &&
         SaveOptimizer(*t->adam, paths.optimizer, error) &&
         WriteDistillHistory(model_path + ".history.csv", state->history,
                             error) &&
         WriteDistillState(paths.state, *state, error);
}

}  // namespace

bool DistillOptions::Check(std::string* error) const {
  if (!net.Check(error)) return false;
  if (epochs < 0) {
    return Fail(error, "epochs = " + std::to_string(epochs) + " must be >= 0");
  }
  if (finetune_epochs < 0) {
    return Fail(error, "finetune_epochs = " + std::to_string(finetune_epochs) +
                           " must be >= 0");
  }
  if (epochs + finetune_epochs < 1) {
    return Fail(error, "epochs + finetune_epochs must be >= 1");
  }
  if (batch_size < 1) {
    return Fail(error,
                "batch_size = " + std::to_string(batch_size) + " must be >= 1");
  }
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) {
    return Fail(error,
                "learning_rate = " + Num(learning_rate) + " must be > 0");
  }
  if (!(finetune_learning_rate > 0.0) ||
      !std::isfinite(finetune_learning_rate)) {
    return Fail(error, "finetune_learning_rate = " +
                           Num(finetune_learning_rate) + " must be > 0");
  }
  if (!(val_fraction >= 0.0 && val_fraction <= 0.5)) {
    return Fail(error,
                "val_fraction = " + Num(val_fraction) + " is outside [0, 0.5]");
  }
  if (max_epochs_this_run < 0) {
    return Fail(error,
                "max_epochs_this_run = " + std::to_string(max_epochs_this_run) +
                    " must be >= 0");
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
  std::vector<int> train, val;
  if (!SplitFrames(options, set, &train, &val, error)) return false;
  summary->num_train_frames = static_cast<int>(train.size());
  summary->num_val_frames = static_cast<int>(val.size());
  const CheckpointPaths paths(model_path);
  DistillState state;
  Trainer t(options, set);
  if (!MakeDirectories(paths.folder, error) ||
      !StartOrResume(options, set, train, paths, &state, &t.net, error)) {
    return false;
  }
  summary->resumed_epochs = state.epochs_done;
  t.net.train();
  t.parameters = NetParameters(t.net);
  t.total = options.epochs + options.finetune_epochs;
  int epochs_this_run = 0;
  for (int epoch = state.epochs_done + 1; epoch <= t.total; ++epoch) {
    if (options.max_epochs_this_run > 0 &&
        epochs_this_run >= options.max_epochs_this_run) {
      break;
    }
    const auto epoch_start = std::chrono::steady_clock::now();
    const bool finetune = epoch > options.epochs;
    if (!PhaseOptimizer(&t, state, paths, finetune, error)) return false;
    SetCosineRate(options, epoch, finetune, t.adam.get());
    EpochRecord record;
    record.epoch = epoch;
    record.phase = t.adam_phase;
    record.train_loss = TrainEpoch(&t, train, epoch, finetune, epoch_start);
    if (!FinishEpoch(&t, val, record, epoch_start, paths, model_path, &state,
                     error)) {
      return false;
    }
    ++epochs_this_run;
    if (options.progress != nullptr) {
      const double eta = state.history.back().seconds * (t.total - epoch);
      if (options.progress_terminal) *options.progress << "\r";
      *options.progress << EpochLine(state.history.back(), t.total, eta) << "\n"
                        << std::flush;
    }
  }
  summary->history = state.history;
  summary->best_epoch = state.best_epoch;
  summary->seconds = SecondsSince(start);
  if (state.epochs_done == t.total) {
    return CopyFile(paths.best, model_path, error);
  }
  return true;
}

}  // namespace fls3d
