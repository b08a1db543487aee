// `fls3d label` as a library call: label every triplet of a sequence (or a
// shard of them) into a folder, frames in parallel, resumably.
//
// Workers: `num_workers` threads each take whole frames in triplet order and
// solve them with one thread and their own Ceres context (label_frame.h). A
// frame's labels depend only on the frame, so the outputs are identical for
// any worker count.
// Resuming: frames whose completion record says they are finished, on the
// same inputs and options (label/label_fingerprint.h), are skipped; everything
// else is (re)labelled, and temporary files a killed run left are removed
// first. A lock (OUT/.label.lock, flock) keeps two runs out of one folder at
// the same time. manifest.csv is rebuilt from the records, atomically, every
// `manifest_interval_s` while the run lasts and at its end, rows in triplet
// order.
#ifndef FLS3D_LABEL_LABEL_RUN_H_
#define FLS3D_LABEL_LABEL_RUN_H_

#include <ostream>
#include <string>
#include <vector>

#include "label/label_frame.h"
#include "label/label_manifest.h"
#include "label/shard.h"

namespace fls3d {

struct LabelRunOptions {
  LabelFrameOptions frame;
  int num_workers = 0;  // >= 0; 0 = one per core
  Shard shard;          // the share of the triplets to label
  // Only this target frame (it must be in the shard); empty = all of them.
  // The manifest still lists every frame of the shard recorded in the folder.
  std::string frame_name;
  // Progress output (null = none); `progress_terminal` redraws one line.
  std::ostream* progress = nullptr;
  bool progress_terminal = false;
  double progress_interval_s = 10.0;  // > 0, between plain log lines
  double manifest_interval_s = 30.0;  // > 0, between manifest rebuilds

  bool Check(std::string* error) const;
};

struct LabelRunSummary {
  int num_frames = 0;   // selected triplets
  int num_resumed = 0;  // found finished and skipped
  // recorded by an earlier run on other inputs or options: labelled again
  int num_changed = 0;
  int num_labelled = 0;  // labelled by this run (any status but failed)
  int num_failed = 0;
  // Of the frames labelled by this run:
  int num_degenerate = 0;
  int num_unexplained = 0;
  double seconds = 0.0;
  std::vector<LabelRecord> records;  // the manifest rows, in triplet order
};

// Labels `dataset` into `output`. False (with an error naming the file or
// field) only when the run cannot start: bad options, unreadable sequence,
// no triplet selected, output folder unusable or locked. Frames that fail
// are counted in summary->num_failed and listed in the manifest.
bool RunLabelling(const LabelRunOptions& options, const std::string& dataset,
                  const std::string& output, LabelRunSummary* summary,
                  std::string* error);

}  // namespace fls3d

#endif  // FLS3D_LABEL_LABEL_RUN_H_
