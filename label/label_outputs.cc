#include "label/label_outputs.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/excerpt.h"
#include "io/json_int.h"
#include "io/npy_file.h"
#include "io/png_image.h"
#include "util/check_error.h"

namespace fls3d {
namespace {

using check::Fail;

// j[key] (a path of keys) as an int: missing keys throw as at() does, and a
// value that is no int is an error naming the field.
bool ReadIntField(const nlohmann::json& value, const std::string& path,
                  const std::string& field, int* out, std::string* error) {
  const JsonIntError result = IntFromJson(value, out);
  if (result == JsonIntError::kNone) return true;
  return Fail(error, path + ": field '" + field +
                         "': " + Excerpt(value.dump()) + " " +
                         JsonIntErrorText(result));
}

constexpr char kDoneSuffix[] = ".done";

// Makes the renames of the folder's entries durable before the completion
// record is written, so that after a crash of the machine (not only of the
// process) a record never outlives the files it names.
bool SyncFolder(const std::string& folder, std::string* error) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    return Fail(error,
                folder + ": cannot open folder: " + std::strerror(errno));
  }
  const bool ok = ::fsync(fd) == 0;
  const int errnum = errno;
  ::close(fd);
  if (!ok) {
    return Fail(error, folder + ": fsync failed: " + std::strerror(errnum));
  }
  return true;
}

nlohmann::json NumberOrNull(double value) {
  return value < 0.0 ? nlohmann::json(nullptr) : nlohmann::json(value);
}

}  // namespace

const std::vector<std::string>& LabelFileSuffixes() {
  static const std::vector<std::string> suffixes = {
      ".elevation.npy", ".sigma.npy",   ".mask.png",
      ".mask.npy",      ".report.json", ".diagnosis.json"};
  return suffixes;
}

std::string CompletionRecordPath(const std::string& folder,
                                 const std::string& name) {
  return JoinPath(folder, name + kDoneSuffix);
}

bool WriteFrameLabels(const std::string& folder, const std::string& name,
                      const FrameLabelFiles& files, LabelRecord* record,
                      std::string* error) {
  CHECK(files.elevation_rad != nullptr && files.training_mask != nullptr);
  const Image& elevation = *files.elevation_rad;
  const Mask& mask = *files.training_mask;
  CHECK(mask.SameShape(elevation.rows(), elevation.cols()));
  Image mask_values(elevation.rows(), elevation.cols(), 0.0f);
  for (size_t p = 0; p < mask.size(); ++p) {
    mask_values.data()[p] = mask[p] != 0 ? 1.0f : 0.0f;
  }
  record->elevation = name + ".elevation.npy";
  record->sigma.clear();
  record->mask = name + ".mask.png";
  record->mask_npy = name + ".mask.npy";
  record->report = name + ".report.json";
  AtomicFileGroup group;  // the frame's files together, then the record
  if (!WriteNpyFloat32(JoinPath(folder, record->elevation), elevation, error)) {
    return false;
  }
  if (files.sigma_rad != nullptr && !files.sigma_rad->empty()) {
    record->sigma = name + ".sigma.npy";
    if (!WriteNpyFloat32(JoinPath(folder, record->sigma), *files.sigma_rad,
                         error)) {
      return false;
    }
  }
  if (!files.diagnosis_json.empty() &&
      !WriteFileAtomically(JoinPath(folder, name + ".diagnosis.json"),
                           files.diagnosis_json, error)) {
    return false;
  }
  return WritePngMask(JoinPath(folder, record->mask), mask, error) &&
         WriteNpyFloat32(JoinPath(folder, record->mask_npy), mask_values,
                         error) &&
         WriteFileAtomically(JoinPath(folder, record->report),
                             files.report_json, error) &&
         group.Commit(error) && SyncFolder(folder, error);
}

bool WriteCompletionRecord(const std::string& folder, const LabelRecord& record,
                           std::string* error) {
  nlohmann::ordered_json j;
  j["index"] = record.index;
  j["frame"] = record.frame;
  j["status"] = LabelStatusName(record.status);
  j["image"] = record.image;
  j["elevation"] = record.elevation;
  j["sigma"] = record.sigma;
  j["mask"] = record.mask;
  j["mask_npy"] = record.mask_npy;
  j["report"] = record.report;
  j["observable_fraction"] = NumberOrNull(record.observable_fraction);
  j["final_cost"] = NumberOrNull(record.final_cost);
  j["num_training_pixels"] = record.num_training_pixels;
  j["error"] = record.error;
  j["inputs"] = record.inputs;
  return WriteFileAtomically(CompletionRecordPath(folder, record.frame),
                             j.dump(2) + "\n", error);
}

bool ReadCompletionRecord(const std::string& folder, const std::string& name,
                          LabelRecord* record, std::string* error) {
  const std::string path = CompletionRecordPath(folder, name);
  std::string text;
  if (!ReadFileToString(path, &text, error)) return false;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    return Fail(error, path + ": not a JSON object");
  }
  LabelRecord r;
  try {
    if (!ReadIntField(j.at("index"), path, "index", &r.index, error)) {
      return false;
    }
    r.frame = j.at("frame").get<std::string>();
    const std::string status = j.at("status").get<std::string>();
    if (!ParseLabelStatus(status, &r.status)) {
      return Fail(error, path + ": field 'status': '" + Excerpt(status) +
                             "' is not " + LabelStatusList());
    }
    r.image = j.at("image").get<std::string>();
    r.elevation = j.at("elevation").get<std::string>();
    r.sigma = j.at("sigma").get<std::string>();
    r.mask = j.at("mask").get<std::string>();
    r.mask_npy = j.at("mask_npy").get<std::string>();
    r.report = j.at("report").get<std::string>();
    const nlohmann::json& fraction = j.at("observable_fraction");
    r.observable_fraction = fraction.is_null() ? -1.0 : fraction.get<double>();
    const nlohmann::json& cost = j.at("final_cost");
    r.final_cost = cost.is_null() ? -1.0 : cost.get<double>();
    if (!ReadIntField(j.at("num_training_pixels"), path, "num_training_pixels",
                      &r.num_training_pixels, error)) {
      return false;
    }
    r.error = j.at("error").get<std::string>();
    // Records of older runs have no fingerprint: their frames are redone.
    if (j.contains("inputs")) r.inputs = j.at("inputs").get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    return Fail(error, path + ": " + e.what());
  }
  if (r.frame != name) {
    return Fail(error, path + ": field 'frame' is '" + Excerpt(r.frame) +
                           "', expected '" + name + "'");
  }
  *record = std::move(r);
  return true;
}

bool IsFinished(const std::string& folder, const LabelRecord& record) {
  if (record.status == kLabelFailed) return false;
  std::error_code ec;
  for (const std::string* path :
       {&record.elevation, &record.sigma, &record.mask, &record.mask_npy,
        &record.report}) {
    if (path->empty() ||
        !std::filesystem::is_regular_file(JoinPath(folder, *path), ec)) {
      return false;
    }
  }
  return true;
}

int RemoveStaleTemporaries(const std::string& folder,
                           const std::vector<std::string>& files) {
  std::error_code ec;
  int removed = 0;
  std::vector<std::string> prefixes;
  for (const std::string& f : files) prefixes.push_back("." + f + ".tmp.");
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] != '.' ||
        name.find(".tmp.") == std::string::npos) {
      continue;
    }
    for (const std::string& prefix : prefixes) {
      if (name.compare(0, prefix.size(), prefix) != 0) continue;
      if (std::filesystem::remove(entry.path(), ec)) ++removed;
      break;
    }
  }
  return removed;
}

bool WriteLabelRunInfo(const std::string& folder, const LabelRunInfo& info,
                       std::string* error) {
  nlohmann::ordered_json j;
  j["dataset"] = info.dataset;
  j["shard"] = {{"index", info.shard_index}, {"count", info.shard_count}};
  j["frames"] = info.num_frames;
  j["finished"] = info.num_finished;
  j["failed"] = info.num_failed;
  if (!info.options.empty()) j["options"] = info.options;
  return WriteFileAtomically(JoinPath(folder, kLabelRunName), j.dump(2) + "\n",
                             error);
}

bool ReadLabelRunInfo(const std::string& folder, LabelRunInfo* info,
                      std::string* error) {
  const std::string path = JoinPath(folder, kLabelRunName);
  std::string text;
  if (!ReadFileToString(path, &text, error)) return false;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    return Fail(error, path + ": not a JSON object");
  }
  try {
    info->dataset = j.at("dataset").get<std::string>();
    const nlohmann::json& shard = j.at("shard");
    if (!ReadIntField(shard.at("index"), path, "shard.index",
                      &info->shard_index, error) ||
        !ReadIntField(shard.at("count"), path, "shard.count",
                      &info->shard_count, error) ||
        !ReadIntField(j.at("frames"), path, "frames", &info->num_frames,
                      error) ||
        !ReadIntField(j.at("finished"), path, "finished", &info->num_finished,
                      error) ||
        !ReadIntField(j.at("failed"), path, "failed", &info->num_failed,
                      error)) {
      return false;
    }
    info->options.clear();
    if (j.contains("options")) {
      if (!j["options"].is_string()) {
        return Fail(error, path + ": field 'options': expected a string");
      }
      info->options = j["options"].get<std::string>();
    }
  } catch (const nlohmann::json::exception& e) {
    return Fail(error, path + ": " + e.what());
  }
  return true;
}

}  // namespace fls3d
