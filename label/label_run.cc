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
LabelRunInfo RunInfo(const LabelRunOptions& options, const std::string& dataset,
                     const std::vector<LabelRecord>& records,
                     const std::vector<char>& listed) {
  const Shard& shard = options.shard;
  LabelRunInfo info;
  // The listed frames' fingerprints all hold these options (ReadEarlierRuns
  // lists no frame labelled with others).
  info.options = LabelOptionsText(options.frame);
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

namespace {

// The frames of one run: the shard's triplets and what earlier runs left.
struct LabelPlan {
  std::vector<int> shard;    // the shard's triplets, index in the sequence
  std::vector<char> wanted;  // per shard frame: asked for (all, or --frame)
  std::vector<LabelRecord> records;  // per shard frame: its record
  std::vector<char> listed;          // per shard frame: listed in the manifest
  std::vector<int> todo;             // shard positions to (re)label
  int total = 0;                     // frames asked for, finished or not
  std::vector<std::string> stale;    // files whose leftovers are removed
  std::vector<LabelRecord> ManifestRows() const {
    std::vector<LabelRecord> rows;
    for (size_t k = 0; k < records.size(); ++k) {
      if (listed[k]) rows.push_back(records[k]);
    }
    return rows;
  }
};

// The shard's triplets, and which of them this run is asked to label (all,
// or --frame's); false when --frame names no triplet of the shard.
bool SelectShard(const LabelRunOptions& options, const std::string& dataset,
                 const std::vector<Triplet>& all, LabelPlan* plan,
                 std::string* error) {
  for (int i = 0; i < static_cast<int>(all.size()); ++i) {
    if (!options.shard.Contains(i)) continue;
    plan->shard.push_back(i);
    plan->wanted.push_back(options.frame_name.empty() ||
                           all[i].target == options.frame_name);
  }
  if (options.frame_name.empty() ||
      std::count(plan->wanted.begin(), plan->wanted.end(), 1) > 0) {
    return true;
  }
  bool exists = false;
  for (const Triplet& t : all) exists |= t.target == options.frame_name;
  return Fail(error, exists
                         ? "frame '" + options.frame_name +
                               "' is not in shard " + options.shard.ToString()
                         : dataset + ": no triplet has target frame '" +
                               options.frame_name + "'");
}

// What earlier runs recorded, and the leftovers of what they did not
// finish. The manifest lists every recorded frame of the shard (also those
// outside --frame); failed ones until they are relabelled.
void ReadEarlierRuns(const LabelRunOptions& options, const Sequence& sequence,
                     const std::vector<Triplet>& all, const std::string& output,
                     LabelPlan* plan, LabelRunSummary* summary) {
  const int n = static_cast<int>(plan->shard.size());
  plan->records.assign(n, LabelRecord());
  plan->listed.assign(n, 0);
  plan->stale = {kLabelManifestName, kLabelRunName};
  for (int k = 0; k < n; ++k) {
    const Triplet& triplet = all[plan->shard[k]];
    LabelRecord& record = plan->records[k];
    const bool wanted = plan->wanted[k];
    std::string ignored;
    const bool recorded =
        ReadCompletionRecord(output, triplet.target, &record, &ignored);
    record.index = plan->shard[k];
    // A record is only as good as its inputs: a frame whose images, poses,
    // sonar.json or options changed since is relabelled (and, outside
    // --frame, no longer listed), never reused.
    bool same_inputs = false;
    if (recorded) {
      std::string now;
      same_inputs =
          LabelFingerprint(options.frame, sequence, triplet, &now, &ignored) &&
          now == record.inputs;
      summary->num_changed +=
          wanted && !same_inputs && record.status != kLabelFailed;
      // The image path is relative to the output folder: taken from the
      // sequence as it is now, not from the record's run.
      record.image = PathRelativeTo(sequence.ImagePath(triplet.target), output);
    }
    const bool finished = recorded && same_inputs && IsFinished(output, record);
    plan->listed[k] =
        finished || (recorded && same_inputs && record.status == kLabelFailed);
    plan->total += wanted;
    if (finished) {
      summary->num_resumed += wanted;
      continue;
    }
    if (!wanted) continue;
    plan->todo.push_back(k);
    for (const std::string& suffix : LabelFileSuffixes()) {
      plan->stale.push_back(triplet.target + suffix);
    }
    plan->stale.push_back(triplet.target + ".done");
  }
}

// The frames run on the shared pool (util/thread_pool.h) from a runner
// thread and fill their own records; the calling thread shows progress and
// rebuilds the manifest from the recorded ones every manifest_interval_s.
void LabelFrames(const LabelRunOptions& options, const Sequence& sequence,
                 const std::vector<Triplet>& all, const std::string& output,
                 std::chrono::steady_clock::time_point start, LabelPlan* plan,
                 LabelRunSummary* summary) {
  const SonarModel sonar(sequence.sonar);
  const int workers =
      std::max(1, std::min(ResolveThreadCount(options.num_workers),
                           static_cast<int>(plan->todo.size())));
  std::mutex mutex;
  std::condition_variable changed;
  int done = summary->num_resumed, failed = 0;
  auto label_one = [&](int t) {
    // One Ceres context (its thread pool) per thread, kept across frames.
    thread_local std::unique_ptr<ceres::Context> context(
        ceres::Context::Create());
    const int k = plan->todo[t];
    LabelRecord record;
    LabelFrame(options.frame, sequence, sonar, plan->shard[k],
               all[plan->shard[k]], context.get(), output, &record);
    std::lock_guard<std::mutex> guard(mutex);
    if (record.status == kLabelFailed) ++failed;
    plan->records[k] = std::move(record);
    plan->listed[k] = 1;
    ++done;
    changed.notify_one();
  };
  std::thread runner;
  if (!plan->todo.empty()) {
    runner = std::thread([&] {
      ParallelFor(static_cast<int>(plan->todo.size()), workers, label_one);
    });
  }
  FrameProgress progress("label", options.progress, options.progress_terminal,
                         options.progress_interval_s);
  double last_manifest_s = 0.0;
  {
    std::unique_lock<std::mutex> guard(mutex);
    while (done < plan->total) {
      changed.wait_for(guard, std::chrono::milliseconds(500));
      const double now = SecondsSince(start);
      if (options.progress != nullptr) {
        progress.Update(done, failed, summary->num_resumed, plan->total, now);
      }
      if (now - last_manifest_s >= options.manifest_interval_s) {
        last_manifest_s = now;
        std::string ignored;  // retried next time, and at the end
        WriteLabelManifest(JoinPath(output, kLabelManifestName),
                           plan->ManifestRows(), &ignored);
      }
    }
  }
  if (runner.joinable()) runner.join();
  summary->seconds = SecondsSince(start);
  if (options.progress != nullptr) {
    progress.Finish(done, failed, summary->num_resumed, plan->total,
                    summary->seconds);
  }
}

}  // namespace

bool RunLabelling(const LabelRunOptions& options, const std::string& dataset,
                  const std::string& output, LabelRunSummary* summary,
                  std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  *summary = LabelRunSummary();
  if (!options.Check(error)) return false;
  Sequence sequence;
  std::vector<Triplet> all;
  LabelPlan plan;
  if (!LoadSequence(dataset, &sequence, error) ||
      !SelectTriplets(sequence, std::string(), &all, error) ||
      !SelectShard(options, dataset, all, &plan, error)) {
    return false;
  }
  FolderLock lock;
  if (!MakeDirectories(output, error) || !lock.Acquire(output, error)) {
    return false;
  }
  ReadEarlierRuns(options, sequence, all, output, &plan, summary);
  // Checked before anything is removed; written now (counts so far) so that
  // a run killed from here on leaves the folder marked as this dataset's and
  // this shard's, and incomplete for the merge.
  const LabelRunInfo before =
      RunInfo(options, dataset, plan.records, plan.listed);
  if (!CheckSameRun(output, before, error) ||
      !WriteLabelRunInfo(output, before, error)) {
    return false;
  }
  RemoveStaleTemporaries(output, plan.stale);
  LabelFrames(options, sequence, all, output, start, &plan, summary);

  summary->num_frames = plan.total;
  summary->records = plan.ManifestRows();
  for (size_t k = 0; k < plan.records.size(); ++k) {
    if (!plan.listed[k] || !plan.wanted[k]) continue;
    summary->num_failed += plan.records[k].status == kLabelFailed;
  }
  // Of the frames this run labelled (the summary line's "labelled N
  // frames (D degenerate, U unexplained)"), not of those resumed.
  for (int k : plan.todo) {
    summary->num_degenerate += plan.records[k].status == kLabelDegenerate;
    summary->num_unexplained += plan.records[k].status == kLabelUnexplained;
  }
  summary->num_labelled =
      plan.total - summary->num_resumed - summary->num_failed;
  return WriteLabelManifest(JoinPath(output, kLabelManifestName),
                            summary->records, error) &&
         WriteLabelRunInfo(output,
                           RunInfo(options, dataset, plan.records, plan.listed),
                           error);
}

}  // namespace fls3d
