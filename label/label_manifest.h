// manifest.csv of `fls3d label`: one row per labelled target frame, the
// table a training script (e.g. a PyTorch Dataset) reads directly.
//
//   index,frame,status,image,elevation,sigma,mask,mask_npy,report,
//   observable_fraction,final_cost,num_training_pixels,error
//
// Paths are relative to the folder holding manifest.csv (a reader joins
// them onto it; an absolute path, which os.path.join also accepts, is used
// only when no relative path exists). A field holding a comma, a double
// quote or a line break is quoted as RFC 4180 says (Python's csv module and
// pandas read it); numbers are written in the shortest form that reads back
// exactly, an unknown number as an empty field.
#ifndef FLS3D_LABEL_LABEL_MANIFEST_H_
#define FLS3D_LABEL_LABEL_MANIFEST_H_

#include <string>
#include <vector>

namespace fls3d {

// What a labelled frame ended as (the `status` column).
//   ok            labels written; the training mask holds its usable pixels
//   degenerate    labels written, but the triplet's motion does not determine
//                 the elevation (diagnostics): the training mask is empty
//   unexplained   labels written, but the solve's photometric self-check
//                 says the images are not explained (verdict unexplained,
//                 σ at the bounds' prior): the training mask is empty
//   not_converged labels written, but the solver's result is not usable
//                 (non-finite or failed refinement): empty training mask
//   failed        no labels (unreadable input, failed write): see `error`
enum class LabelStatus {
  kOk,
  kDegenerate,
  kUnexplained,
  kNotConverged,
  kFailed
};
constexpr LabelStatus kLabelOk = LabelStatus::kOk;
constexpr LabelStatus kLabelDegenerate = LabelStatus::kDegenerate;
constexpr LabelStatus kLabelUnexplained = LabelStatus::kUnexplained;
constexpr LabelStatus kLabelNotConverged = LabelStatus::kNotConverged;
constexpr LabelStatus kLabelFailed = LabelStatus::kFailed;

// The status as the manifest and the records write it ("not_converged").
const char* LabelStatusName(LabelStatus status);
// The status named `name`; false (and `*status` untouched) for any other text.
bool ParseLabelStatus(const std::string& name, LabelStatus* status);
// "ok, degenerate, ... or failed": every name, for an error message.
std::string LabelStatusList();

struct LabelRecord {
  int index = -1;     // the triplet's position in the sequence's triplets
  std::string frame;  // target frame NAME
  LabelStatus status = kLabelFailed;
  // Paths (see the header comment); empty when not written.
  std::string image;      // the target's images/NAME.png
  std::string elevation;  // NAME.elevation.npy
  std::string sigma;      // NAME.sigma.npy
  std::string mask;       // NAME.mask.png
  std::string mask_npy;   // NAME.mask.npy (the same mask as <f4 0/1)
  std::string report;     // NAME.report.json
  double observable_fraction = -1.0;  // 0..1; < 0 = unknown
  double final_cost = -1.0;           // solver's final cost; < 0 = unknown
  int num_training_pixels = 0;        // non-zero pixels of the training mask
  std::string error;                  // why the frame failed
  // Not a manifest column: kept in the completion record (NAME.done) only,
  // the fingerprint of the frame's inputs and options
  // (label/label_fingerprint.h); empty = unknown (an older record).
  std::string inputs;
};

// The column names, in order.
const std::vector<std::string>& LabelManifestColumns();

// The CSV text of `records` (in the given order), header first.
std::string LabelManifestCsv(const std::vector<LabelRecord>& records);

// Parses manifest text read from `path` (for messages). Columns are found by
// name. Errors name the file, line and column.
bool ParseLabelManifest(const std::string& text, const std::string& path,
                        std::vector<LabelRecord>* records, std::string* error);

bool ReadLabelManifest(const std::string& path,
                       std::vector<LabelRecord>* records, std::string* error);
// Writes atomically (io/atomic_file.h): readers never see half a manifest.
bool WriteLabelManifest(const std::string& path,
                        const std::vector<LabelRecord>& records,
                        std::string* error);

// `path` relative to folder `base` (both resolved against the current
// folder first), or `path` made absolute when no relative path exists.
std::string PathRelativeTo(const std::string& path, const std::string& base);

// A record's paths, relative to folder `from`, rewritten relative to folder
// `to` (used when merging shard manifests into another folder).
LabelRecord RebaseLabelRecord(const LabelRecord& record,
                              const std::string& from, const std::string& to);

}  // namespace fls3d

#endif  // FLS3D_LABEL_LABEL_MANIFEST_H_
