// The files `fls3d label` writes into its output folder OUT:
//   NAME.elevation.npy  <f4 (H, W) radians, NaN outside the solved pixels
//   NAME.sigma.npy      <f4 (H, W) radians, posterior σ(φ) (diagnostics)
//   NAME.mask.png       8-bit 0/255: the pixels worth training on
//   NAME.mask.npy       the same mask as <f4 0/1 (numpy cannot read PNG)
//   NAME.report.json    the solve report (writers/solve_outputs.h) + "label"
//   NAME.diagnosis.json the diagnosis (FORMAT.md, writers/diagnosis_outputs.h)
//   NAME.done           the completion record, written last (see below)
//   manifest.csv        label/label_manifest.h
//   label_run.json      what the run covered: dataset, shard, frame counts
//
// Completion: NAME.done (a JSON copy of the frame's manifest row) is written
// atomically only after every other file of the frame is in place (each one
// written atomically and fsync'd, then the folder fsync'd). A frame counts
// as finished when its record exists, says anything but failed,
// and names files that all exist; anything else is redone, overwriting the
// leftovers. A "failed" record is kept for the manifest and retried on the
// next run.
#ifndef FLS3D_LABEL_LABEL_OUTPUTS_H_
#define FLS3D_LABEL_LABEL_OUTPUTS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "label/label_manifest.h"
#include "solver/image.h"
#include "solver/mask.h"

namespace fls3d {

constexpr char kLabelManifestName[] = "manifest.csv";
constexpr char kLabelRunName[] = "label_run.json";

// The file name suffixes of one frame's labels (".elevation.npy", ...),
// without the completion record.
const std::vector<std::string>& LabelFileSuffixes();
std::string CompletionRecordPath(const std::string& folder,
                                 const std::string& name);

// The label files of one frame. `sigma_rad` may be null or empty and
// `diagnosis_json` empty (not written; the record's sigma path stays empty).
// The JSON texts are written as given.
struct FrameLabelFiles {
  const Image* elevation_rad = nullptr;
  const Image* sigma_rad = nullptr;
  const Mask* training_mask = nullptr;  // 0/1, elevation's shape
  std::string report_json;
  std::string diagnosis_json;
};

// Writes the files of `name` into `folder`, each atomically, fsyncs the
// folder, and fills the record's label paths (relative to `folder`).
bool WriteFrameLabels(const std::string& folder, const std::string& name,
                      const FrameLabelFiles& files, LabelRecord* record,
                      std::string* error);

// The completion record of a frame: written atomically, after its files.
bool WriteCompletionRecord(const std::string& folder, const LabelRecord& record,
                           std::string* error);
// Reads NAME.done. False (with the reason) when missing or unreadable.
bool ReadCompletionRecord(const std::string& folder, const std::string& name,
                          LabelRecord* record, std::string* error);
// True when `record` (read back from `folder`) is finished: a status other
// than failed, and all its label files (elevation, sigma, both masks,
// report) exist.
bool IsFinished(const std::string& folder, const LabelRecord& record);

// Removes the temporary files (io/atomic_file.h names them
// ".FILE.tmp.<pid>.<n>") that an interrupted run left for any of `files`
// (final file names in `folder`). Returns how many were removed.
int RemoveStaleTemporaries(const std::string& folder,
                           const std::vector<std::string>& files);

// label_run.json: what one run (or shard) of `fls3d label` covered, so that
// merging can tell a complete set of shards from an incomplete one.
struct LabelRunInfo {
  std::string dataset;  // absolute path of the sequence folder
  int shard_index = 0;
  int shard_count = 1;
  int num_frames = 0;    // triplets in this shard
  int num_finished = 0;  // any status but failed
  int num_failed = 0;
  // The options every listed frame was labelled with (label_fingerprint.h's
  // LabelOptionsText): shards labelled with others must not be merged.
  // Empty = unknown (a run before the field).
  std::string options;
};
bool WriteLabelRunInfo(const std::string& folder, const LabelRunInfo& info,
                       std::string* error);
bool ReadLabelRunInfo(const std::string& folder, LabelRunInfo* info,
                      std::string* error);

}  // namespace fls3d

#endif  // FLS3D_LABEL_LABEL_OUTPUTS_H_
