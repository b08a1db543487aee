#include "label/label_run.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include "io/atomic_file.h"
#include "io/label_outputs.h"
#include "label/label_progress.h"
#include "solver/check_error.h"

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

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

bool LabelRunOptions::Check(std::string* error) const {
  std::string why;
  if (!frame.Check(&why)) return Fail(error, "frame.solver." + why);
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
  // The shard's triplets, with their index in the whole sequence.
  std::vector<int> selected;
  for (int i = 0; i < static_cast<int>(all.size()); ++i) {
    if (!options.frame_name.empty() && all[i].target != options.frame_name) {
      continue;
    }
    if (options.shard.Contains(i)) selected.push_back(i);
  }
  if (!options.frame_name.empty() && selected.empty()) {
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

  // What an earlier run finished, and the leftovers of what it did not.
  const int n = static_cast<int>(selected.size());
  summary->num_frames = n;
  summary->records.resize(n);
  std::vector<int> todo;
  std::vector<std::string> stale = {kLabelManifestName, kLabelRunName};
  for (int k = 0; k < n; ++k) {
    const std::string& name = all[selected[k]].target;
    LabelRecord record;
    std::string ignored;
    if (ReadCompletionRecord(output, name, &record, &ignored) &&
        IsFinished(output, record)) {
      record.index = selected[k];
      summary->records[k] = record;
      ++summary->num_resumed;
      continue;
    }
    todo.push_back(k);
    for (const std::string& suffix : LabelFileSuffixes()) {
      stale.push_back(name + suffix);
    }
    stale.push_back(name + ".done");
  }
  RemoveStaleTemporaries(output, stale);

  // The pool. Workers fill their own records; the main thread shows progress
  // and rebuilds the manifest from the finished ones.
  const int workers = std::max(
      1, std::min(options.num_workers > 0
                      ? options.num_workers
                      : static_cast<int>(std::thread::hardware_concurrency()),
                  static_cast<int>(todo.size())));
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<char> finished(n, 0);
  for (int k = 0; k < n; ++k) finished[k] = summary->records[k].index >= 0;
  int done = summary->num_resumed, failed = 0;
  std::atomic<size_t> next(0);
  auto work = [&]() {
    std::unique_ptr<ceres::Context> context(ceres::Context::Create());
    for (size_t t = next++; t < todo.size(); t = next++) {
      const int k = todo[t];
      LabelRecord record;
      LabelFrame(options.frame, sequence, sonar, selected[k], all[selected[k]],
                 context.get(), output, &record);
      std::lock_guard<std::mutex> guard(mutex);
      if (record.status == kLabelFailed) ++failed;
      summary->records[k] = std::move(record);
      finished[k] = 1;
      ++done;
      changed.notify_one();
    }
  };
  std::vector<std::thread> pool;
  if (!todo.empty()) {
    for (int w = 0; w < workers; ++w) pool.emplace_back(work);
  }

  LabelProgress progress(options.progress, options.progress_terminal,
                         options.progress_interval_s);
  auto finished_records = [&]() {
    std::vector<LabelRecord> rows;
    for (int k = 0; k < n; ++k) {
      if (finished[k]) rows.push_back(summary->records[k]);
    }
    return rows;
  };
  double last_manifest_s = 0.0;
  {
    std::unique_lock<std::mutex> guard(mutex);
    while (done < n) {
      changed.wait_for(guard, std::chrono::milliseconds(500));
      const double now = SecondsSince(start);
      if (options.progress != nullptr) {
        progress.Update(done, failed, summary->num_resumed, n, now);
      }
      if (now - last_manifest_s >= options.manifest_interval_s) {
        last_manifest_s = now;
        std::string ignored;  // retried next time, and at the end
        WriteLabelManifest(JoinPath(output, kLabelManifestName),
                           finished_records(), &ignored);
      }
    }
  }
  for (std::thread& t : pool) t.join();
  summary->seconds = SecondsSince(start);
  if (options.progress != nullptr) {
    progress.Finish(done, failed, summary->num_resumed, n, summary->seconds);
  }

  LabelRunInfo info;
  std::error_code ec;
  info.dataset = std::filesystem::weakly_canonical(
                     std::filesystem::absolute(dataset, ec), ec)
                     .string();
  info.shard_index = options.shard.index;
  info.shard_count = options.shard.count;
  info.num_frames = n;
  for (const LabelRecord& r : summary->records) {
    if (r.status == kLabelFailed) {
      ++summary->num_failed;
      ++info.num_failed;
    } else {
      ++info.num_finished;
      if (r.status == kLabelDegenerate) ++summary->num_degenerate;
    }
  }
  summary->num_labelled = info.num_finished - summary->num_resumed;
  return WriteLabelManifest(JoinPath(output, kLabelManifestName),
                            summary->records, error) &&
         WriteLabelRunInfo(output, info, error);
}

}  // namespace fls3d
