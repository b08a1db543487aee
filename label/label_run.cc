#include "label/label_run.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include "io/atomic_file.h"
#include "label/label_fingerprint.h"
#include "label/label_outputs.h"
#include "util/check_error.h"
#include "util/progress.h"
#include "util/thread_pool.h"
#include "util/timer.h"

namespace fls3d {
namespace {

using check::Fail;
using check::Num;

// An exclusive flock on OUT/.label.lock for the life of the run. The kernel
// drops it when the process dies, so a killed run never blocks the next one.
class FolderLock {
 public:
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool Acquire(const std::string& folder, std::string* error) {
    const std::string path = JoinPath(folder, ".label.lock");
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) return Fail(error, path + ": cannot open the lock file");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      return Fail(error, folder +
                             ": another fls3d label run is using this output "
                             "folder (" +
                             path + " is locked)");
    }
    return true;
  }

 private:
  int fd_ = -1;
};

// What `output` covers, from the records: the shard's frames, and those
// recorded finished or failed (listed).
LabelRunInfo RunInfo(const std::string& dataset, const Shard& shard,
                     const std::vector<LabelRecord>& records,
                     const std::vector<char>& listed) {
  LabelRunInfo info;
  std::error_code ec;
  info.dataset = std::filesystem::weakly_canonical(
                     std::filesystem::absolute(dataset, ec), ec)
                     .string();
  info.shard_index = shard.index;
  info.shard_count = shard.count;
  info.num_frames = static_cast<int>(records.size());
  for (size_t k = 0; k < records.size(); ++k) {
    if (!listed[k]) continue;
    const bool failed = records[k].status == kLabelFailed;
    info.num_failed += failed;
    info.num_finished += !failed;
  }
  return info;
}

// An output folder holds the frames of one dataset. Without this check, a
// run of another sequence into it (simulated ones share frame names) would
// take the frames recorded there as finished. Another shard of the same
// dataset may reuse them (they are the same frames); label_run.json then
// names the new shard, and the merge checks the shard counts.
bool CheckSameRun(const std::string& output, const LabelRunInfo& ours,
                  std::string* error) {
  const std::string path = JoinPath(output, kLabelRunName);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return true;
  LabelRunInfo theirs;
  if (!ReadLabelRunInfo(output, &theirs, error)) return false;
  if (theirs.dataset == ours.dataset) return true;
  return Fail(error, path + ": field 'dataset' is " + theirs.dataset +
                         ", not " + ours.dataset +
                         ": the folder holds labels of another sequence; use "
                         "another --output, or remove " +
                         output + " to label it afresh");
}

}  // namespace

bool LabelRunOptions::Check(std::string* error) const {
  std::string why;
  if (!frame.Check(&why)) return Fail(error, "frame." + why);
  if (num_workers < 0) {
    return Fail(error, "num_workers = " + std::to_string(num_workers) +
                           " must be >= 0 (0 = one per core)");
  }
  if (!shard.Check(&why)) return Fail(error, "shard: " + why);
  if (!(progress_interval_s > 0.0)) {
    return Fail(error, "progress_interval_s = " + Num(progress_interval_s) +
                           " must be > 0");
  }
  if (!(manifest_interval_s > 0.0)) {
    return Fail(error, "manifest_interval_s = " + Num(manifest_interval_s) +
                           " must be > 0");
  }
  return true;
}

bool RunLabelling(const LabelRunOptions& options, const std::string& dataset,
                  const std::string& output, LabelRunSummary* summary,
                  std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  *summary = LabelRunSummary();
  if (!options.Check(error)) return false;
  Sequence sequence;
  std::vector<Triplet> all;
  if (!LoadSequence(dataset, &sequence, error) ||
      !SelectTriplets(sequence, std::string(), &all, error)) {
    return false;
  }
  // The shard's triplets, with their index in the whole sequence, and which
  // of them this run is asked to label (all, or --frame's).
  std::vector<int> shard;
  std::vector<char> wanted;
  for (int i = 0; i < static_cast<int>(all.size()); ++i) {
    if (!options.shard.Contains(i)) continue;
    shard.push_back(i);
    wanted.push_back(options.frame_name.empty() ||
                     all[i].target == options.frame_name);
  }
  if (!options.frame_name.empty() &&
      std::count(wanted.begin(), wanted.end(), 1) == 0) {
    bool exists = false;
    for (const Triplet& t : all) exists |= t.target == options.frame_name;
    return Fail(error, exists
                           ? "frame '" + options.frame_name +
                                 "' is not in shard " + options.shard.ToString()
                           : dataset + ": no triplet has target frame '" +
                                 options.frame_name + "'");
  }
  const SonarModel sonar(sequence.sonar);
  FolderLock lock;
  if (!MakeDirectories(output, error) || !lock.Acquire(output, error)) {
    return false;
  }

  // What earlier runs recorded, and the leftovers of what they did not
  // finish. The manifest lists every recorded frame of the shard (also those
  // outside --frame); failed ones until they are relabelled.
  const int n = static_cast<int>(shard.size());
  std::vector<LabelRecord> records(n);
  std::vector<char> listed(n, 0);
  std::vector<int> todo;
  int total = 0;  // frames this run is asked for, finished or not
  std::vector<std::string> stale = {kLabelManifestName, kLabelRunName};
  for (int k = 0; k < n; ++k) {
    const std::string& name = all[shard[k]].target;
    std::string ignored;
    const bool recorded =
        ReadCompletionRecord(output, name, &records[k], &ignored);
    records[k].index = shard[k];
    // A record is only as good as its inputs: a frame whose images, poses,
    // sonar.json or options changed since is relabelled (and, outside
    // --frame, no longer listed), never reused.
    bool same_inputs = false;
    if (recorded) {
      std::string now;
      same_inputs = LabelFingerprint(options.frame, sequence, all[shard[k]],
                                     &now, &ignored) &&
                    now == records[k].inputs;
      summary->num_changed +=
          wanted[k] && !same_inputs && records[k].status != kLabelFailed;
      // The image path is relative to the output folder: taken from the
      // sequence as it is now, not from the record's run.
      records[k].image =
          PathRelativeTo(sequence.ImagePath(all[shard[k]].target), output);
    }
    const bool finished =
        recorded && same_inputs && IsFinished(output, records[k]);
    listed[k] = finished ||
                (recorded && same_inputs && records[k].status == kLabelFailed);
    total += wanted[k];
    if (finished) {
      summary->num_resumed += wanted[k];
      continue;
    }
    if (!wanted[k]) continue;
    todo.push_back(k);
    for (const std::string& suffix : LabelFileSuffixes()) {
      stale.push_back(name + suffix);
    }
    stale.push_back(name + ".done");
  }
  // Checked before anything is removed; written now (counts so far) so that
  // a run killed from here on leaves the folder marked as this dataset's and
  // this shard's, and incomplete for the merge.
  const LabelRunInfo before = RunInfo(dataset, options.shard, records, listed);
  if (!CheckSameRun(output, before, error) ||
      !WriteLabelRunInfo(output, before, error)) {
    return false;
  }
  RemoveStaleTemporaries(output, stale);
  auto manifest_rows = [&]() {
    std::vector<LabelRecord> rows;
    for (int k = 0; k < n; ++k) {
      if (listed[k]) rows.push_back(records[k]);
    }
    return rows;
  };

  // The frames run on the shared pool (util/thread_pool.h) from a runner
  // thread and fill their own records; this thread shows progress and
  // rebuilds the manifest from the recorded ones.
  const int workers = std::max(
      1, std::min(options.num_workers > 0
                      ? options.num_workers
                      : static_cast<int>(std::thread::hardware_concurrency()),
                  static_cast<int>(todo.size())));
  std::mutex mutex;
  std::condition_variable changed;
  int done = summary->num_resumed, failed = 0;
  auto label_one = [&](int t) {
    // One Ceres context (its thread pool) per thread, kept across frames.
    thread_local std::unique_ptr<ceres::Context> context(
        ceres::Context::Create());
    const int k = todo[t];
    LabelRecord record;
    LabelFrame(options.frame, sequence, sonar, shard[k], all[shard[k]],
               context.get(), output, &record);
    std::lock_guard<std::mutex> guard(mutex);
    if (record.status == kLabelFailed) ++failed;
    records[k] = std::move(record);
    listed[k] = 1;
    ++done;
    changed.notify_one();
  };
  std::thread runner;
  if (!todo.empty()) {
    runner = std::thread([&] {
      ParallelFor(static_cast<int>(todo.size()), workers, label_one);
    });
  }

  FrameProgress progress("label", options.progress, options.progress_terminal,
                         options.progress_interval_s);
  double last_manifest_s = 0.0;
  {
    std::unique_lock<std::mutex> guard(mutex);
    while (done < total) {
      changed.wait_for(guard, std::chrono::milliseconds(500));
      const double now = SecondsSince(start);
      if (options.progress != nullptr) {
        progress.Update(done, failed, summary->num_resumed, total, now);
      }
      if (now - last_manifest_s >= options.manifest_interval_s) {
        last_manifest_s = now;
        std::string ignored;  // retried next time, and at the end
        WriteLabelManifest(JoinPath(output, kLabelManifestName),
                           manifest_rows(), &ignored);
      }
    }
  }
  if (runner.joinable()) runner.join();
  summary->seconds = SecondsSince(start);
  if (options.progress != nullptr) {
    progress.Finish(done, failed, summary->num_resumed, total,
                    summary->seconds);
  }

  summary->num_frames = total;
  summary->records = manifest_rows();
  for (int k = 0; k < n; ++k) {
    if (!listed[k] || !wanted[k]) continue;
    summary->num_failed += records[k].status == kLabelFailed;
    summary->num_degenerate += records[k].status == kLabelDegenerate;
  }
  summary->num_labelled = total - summary->num_resumed - summary->num_failed;
  return WriteLabelManifest(JoinPath(output, kLabelManifestName),
                            summary->records, error) &&
         WriteLabelRunInfo(
             output, RunInfo(dataset, options.shard, records, listed), error);
}

}  // namespace fls3d
