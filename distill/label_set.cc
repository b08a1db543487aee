#include "distill/label_set.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "distill/triplet_tensors.h"
#include "io/npy_file.h"
#include "io/png_image.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "label/label_manifest.h"
#include "label/label_outputs.h"
#include "util/check_error.h"

namespace fls3d {
namespace {

std::string InFolder(const std::string& folder, const std::string& path) {
  return (std::filesystem::path(folder) / path).string();
}

bool SameSonar(const SonarGeometry& a, const SonarGeometry& b) {
  return a.num_range_bins == b.num_range_bins && a.num_beams == b.num_beams &&
         a.elevation_aperture_deg == b.elevation_aperture_deg &&
         a.range_min_m == b.range_min_m && a.range_max_m == b.range_max_m;
}

// One manifest row into a frame (sigma kept in `weight` until the set's σ_ref
// is known).
bool LoadFrame(const std::string& folder, const LabelRecord& record,
               const Sequence& sequence, const SonarModel& sonar,
               DistillFrame* frame, std::string* error) {
  const Triplet* triplet = nullptr;
  for (const Triplet& t : sequence.triplets) {
    if (t.target == record.frame) triplet = &t;
  }
  if (triplet == nullptr) {
    *error = sequence.root + ": no triplet has target frame '" + record.frame +
             "' (row of " + InFolder(folder, "manifest.csv") + ")";
    return false;
  }
  TripletData data;
  if (!LoadTripletData(sequence, *triplet, sonar, &data, error)) return false;
  const int rows = sonar.rows(), cols = sonar.cols();
  Image label, sigma;
  Mask training_mask;
  if (!ReadNpyFloat32(InFolder(folder, record.elevation), rows, cols, &label,
                      error) ||
      !ReadNpyFloat32(InFolder(folder, record.sigma), rows, cols, &sigma,
                      error) ||
      !ReadPngMask(InFolder(folder, record.mask), rows, cols, &training_mask,
                   error)) {
    return false;
  }
  frame->name = record.frame;
  frame->label_folder = folder;
  TripletTensors triplet_tensors = ToTensors(data.problem);
  frame->image = triplet_tensors.target;
  frame->signal_mask = triplet_tensors.mask;
  frame->sources = triplet_tensors.sources;
  frame->rotations = triplet_tensors.rotations;
  frame->translations = triplet_tensors.translations;
  torch::Tensor train = MaskTensor(training_mask);
  torch::Tensor label_t = ImageTensor(label);
  torch::Tensor sigma_t = ImageTensor(sigma);
  const torch::Tensor usable =
      (train > 0.5) & torch::isfinite(label_t) & torch::isfinite(sigma_t);
  frame->label = torch::where(usable, label_t, torch::zeros_like(label_t));
  // Holds σ on usable pixels and -1 elsewhere until weights are computed.
  frame->weight = torch::where(usable, sigma_t, -torch::ones_like(sigma_t));
  if (data.has_truth) {
    torch::Tensor truth = ImageTensor(data.truth_elevation_rad);
    frame->truth_mask = (torch::isfinite(truth) & (frame->signal_mask > 0.5))
                            .to(torch::kFloat32);
    frame->truth = torch::nan_to_num(truth, 0.0, 0.0, 0.0);
  }
  return true;
}

}  // namespace

bool LabelSetOptions::Check(std::string* error) const {
  if (!(sigma_floor_fraction > 0.0) || !std::isfinite(sigma_floor_fraction)) {
    return check::Fail(
        error, "sigma_floor_fraction = " + check::Num(sigma_floor_fraction) +
                   " must be > 0");
  }
  if (!(max_weight >= 1.0) || !std::isfinite(max_weight)) {
    return check::Fail(
        error, "max_weight = " + check::Num(max_weight) + " must be >= 1");
  }
  return true;
}

bool LoadLabelSet(const std::vector<std::string>& label_folders,
                  const LabelSetOptions& options, LabelSet* set,
                  std::string* error) {
  if (!options.Check(error)) return false;
  *set = LabelSet();
  if (label_folders.empty()) {
    *error = "no label folder given";
    return false;
  }
  bool have_sonar = false;
  bool all_truth = true;
  for (const std::string& folder : label_folders) {
    std::vector<LabelRecord> records;
    if (!ReadLabelManifest(InFolder(folder, "manifest.csv"), &records, error)) {
      return false;
    }
    std::string dataset = options.dataset;
    if (dataset.empty()) {
      LabelRunInfo info;
      std::string why;
      if (!ReadLabelRunInfo(folder, &info, &why)) {
        *error = why + " (or name the sequence with --dataset)";
        return false;
      }
      dataset = info.dataset;
    }
    Sequence sequence;
    if (!LoadSequence(dataset, &sequence, error)) return false;
    if (!have_sonar) {
      set->sonar = sequence.sonar;
      have_sonar = true;
    } else if (!SameSonar(set->sonar, sequence.sonar)) {
      *error = dataset +
               ": sonar.json differs from the first label folder's sequence "
               "(num_range_bins, num_beams, range or elevation_aperture_deg)";
      return false;
    }
    const SonarModel sonar(sequence.sonar);
    set->num_rows_read += static_cast<int>(records.size());
    for (const LabelRecord& record : records) {
      if (record.status != kLabelOk || record.num_training_pixels <= 0) {
        ++set->num_left_out;
        continue;
      }
      DistillFrame frame;
      if (!LoadFrame(folder, record, sequence, sonar, &frame, error)) {
        return false;
      }
      all_truth = all_truth && frame.truth.defined();
      set->frames.push_back(std::move(frame));
    }
  }
  if (set->frames.empty()) {
    *error = "no usable frame (status ok with training pixels) in " +
             std::to_string(set->num_rows_read) + " manifest rows";
    return false;
  }
  set->has_truth = all_truth;

  // σ_ref: the median σ of every training pixel of the set.
  std::vector<torch::Tensor> sigmas;
  for (const DistillFrame& f : set->frames) {
    sigmas.push_back(f.weight.masked_select(f.weight > 0.0));
  }
  const torch::Tensor all = torch::cat(sigmas);
  set->sigma_ref_rad = all.numel() > 0 ? all.median().item<double>() : 1.0;
  if (!(set->sigma_ref_rad > 0.0)) set->sigma_ref_rad = 1.0;
  const double floor = options.sigma_floor_fraction * set->sigma_ref_rad;
  for (DistillFrame& f : set->frames) {
    const torch::Tensor usable = f.weight > 0.0;
    const torch::Tensor w = (set->sigma_ref_rad / f.weight.clamp_min(floor))
                                .clamp_max(options.max_weight);
    f.weight = torch::where(usable, w, torch::zeros_like(w));
  }
  return true;
}

std::vector<int> ValidationFrames(int num_frames, double fraction) {
  std::vector<int> out;
  if (!(fraction > 0.0) || num_frames < 2) return out;
  const int k = std::max(2, static_cast<int>(std::lround(1.0 / fraction)));
  for (int i = k - 1; i < num_frames; i += k) out.push_back(i);
  if (out.empty()) out.push_back(num_frames - 1);
  return out;
}

}  // namespace fls3d
