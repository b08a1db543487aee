#include "label/label_merge.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include "io/atomic_file.h"
#include "label/label_outputs.h"
#include "util/check_error.h"

namespace fls3d {

using check::Fail;

namespace {

bool SameFolder(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path pa = fs::weakly_canonical(fs::absolute(a, ec), ec);
  const fs::path pb = fs::weakly_canonical(fs::absolute(b, ec), ec);
  return !ec && pa == pb;
}

// The first "key=value" item of options text `a` that `b` does not hold;
// empty when `b` only holds more items.
std::string FirstDifference(const std::string& a, const std::string& b) {
  std::istringstream in_a(a), in_b(b);
  std::string item_a, item_b;
  while (in_a >> item_a) {
    if (!(in_b >> item_b) || item_a != item_b) return item_a;
  }
  return "";
}

// Both runs recorded their options (label_run.json before the field did
// not) and they differ: the shards' labels belong to different maps.
bool SameOptions(const std::string& run, const LabelRunInfo& info,
                 const std::string& first_folder, const LabelRunInfo& first,
                 std::string* error) {
  if (info.options.empty() || first.options.empty() ||
      info.options == first.options) {
    return true;
  }
  const std::string ours = FirstDifference(info.options, first.options);
  const std::string theirs = FirstDifference(first.options, info.options);
  return Fail(error, run + ": field 'options' has " +
                         (ours.empty() ? "no " + theirs : ours) + ", but " +
                         first_folder + " labelled with " +
                         (theirs.empty() ? "no " + ours : theirs) +
                         " (label every shard with the same options)");
}

}  // namespace

bool MergeLabelShards(const std::vector<std::string>& shard_folders,
                      const std::string& output,
                      std::vector<LabelRecord>* merged, std::string* error) {
  if (shard_folders.empty()) return Fail(error, "no shard folder to merge");
  // Writing into a shard would replace that shard's own manifest with the
  // merged one (and break the next merge).
  for (const std::string& folder : shard_folders) {
    if (SameFolder(folder, output)) {
      return Fail(error, "the output folder " + output + " is shard folder " +
                             folder + "; merge into a folder of its own");
    }
  }
  std::vector<LabelRecord> rows;
  std::map<int, std::string> shard_of;       // shard index -> folder
  std::map<std::string, std::string> owner;  // frame -> folder
  LabelRunInfo first;
  for (size_t s = 0; s < shard_folders.size(); ++s) {
    const std::string& folder = shard_folders[s];
    LabelRunInfo info;
    std::vector<LabelRecord> records;
    if (!ReadLabelRunInfo(folder, &info, error) ||
        !ReadLabelManifest(JoinPath(folder, kLabelManifestName), &records,
                           error)) {
      return false;
    }
    const std::string run = JoinPath(folder, kLabelRunName);
    if (s == 0) first = info;
    if (info.dataset != first.dataset) {
      return Fail(error, run + ": field 'dataset' is " + info.dataset +
                             ", but " + shard_folders[0] + " labelled " +
                             first.dataset);
    }
    if (info.shard_count != first.shard_count) {
      return Fail(error, run + ": field 'shard.count' is " +
                             std::to_string(info.shard_count) + ", but " +
                             shard_folders[0] + " is one of " +
                             std::to_string(first.shard_count) + " shards");
    }
    if (!SameOptions(run, info, shard_folders[0], first, error)) return false;
    const auto [it, inserted] = shard_of.emplace(info.shard_index, folder);
    if (!inserted) {
      return Fail(error, folder + " and " + it->second + " are both shard " +
                             std::to_string(info.shard_index) + "/" +
                             std::to_string(info.shard_count));
    }
    if (info.num_finished + info.num_failed != info.num_frames ||
        static_cast<int>(records.size()) != info.num_frames) {
      return Fail(error,
                  folder + ": shard " + std::to_string(info.shard_index) + "/" +
                      std::to_string(info.shard_count) + " is incomplete (" +
                      std::to_string(records.size()) + " of " +
                      std::to_string(info.num_frames) +
                      " frames recorded); resume it first");
    }
    for (const LabelRecord& r : records) {
      const auto [o, fresh] = owner.emplace(r.frame, folder);
      if (!fresh) {
        return Fail(error, "frame '" + r.frame + "' is in both " + o->second +
                               " and " + folder);
      }
      rows.push_back(RebaseLabelRecord(r, folder, output));
    }
  }
  for (int i = 0; i < first.shard_count; ++i) {
    if (shard_of.count(i) == 0) {
      return Fail(error, "shard " + std::to_string(i) + "/" +
                             std::to_string(first.shard_count) +
                             " is missing from the folders to merge");
    }
  }
  std::sort(rows.begin(), rows.end(),
            [](const LabelRecord& a, const LabelRecord& b) {
              return a.index < b.index;
            });
  if (!MakeDirectories(output, error) ||
      !WriteLabelManifest(JoinPath(output, kLabelManifestName), rows, error)) {
    return false;
  }
  if (merged != nullptr) *merged = std::move(rows);
  return true;
}

}  // namespace fls3d
