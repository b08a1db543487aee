// Conversion of an ARIS recording into a FORMAT.md sequence folder (the
// library half of `fls3d import-aris`; docs/aris_import.md). Two steps, so
// that nothing is written before the whole input is validated:
//   PlanArisImport   reads the file layout and every selected frame header,
//                    the beam table and the poses; writes nothing.
//   WriteArisImport  reads the samples frame by frame and writes the folder.
#ifndef FLS3D_ARIS_ARIS_IMPORT_H_
#define FLS3D_ARIS_ARIS_IMPORT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "aris/aris_beam_table.h"
#include "aris/aris_file.h"
#include "io/frames_csv.h"
#include "solver/image.h"
#include "solver/sonar_model.h"

namespace fls3d {

struct ArisImportOptions {
  int range_bins = 0;              // output rows H; 0 = one row per ARIS sample
  int64_t begin_frame = 0;         // first frame (file position), inclusive
  int64_t end_frame = -1;          // one past the last frame; -1 = end of file
  std::string poses_path;          // TUM poses; empty = identity placeholders
  double pose_tolerance_s = 0.05;  // max |frame time - pose time| [s]
  std::string beam_table_path;     // empty = built-in table for the beams
  double elevation_aperture_deg = 0.0;  // 0 = by model (14 for every ARIS)
  std::string model;                    // "1200", "1800", "3000"; "" = auto
  int preview_width_px = 512;           // fan preview width; 0 = none

  // False with a message naming the field, its value and the bound.
  bool Check(std::string* error) const;
};

struct ArisImportPlan {
  ArisFile file;
  std::vector<ArisFrameHeader> frames;  // the selected frames, in file order
  std::vector<FramePose> poses;         // name and pose of each frame
  bool placeholder_poses = true;        // identity poses (no --poses)
  SonarGeometry sonar;                  // what sonar.json will hold
  ArisModel model = ArisModel::kUnknown;
  std::string beam_table_source;
  std::vector<std::string> warnings;  // one line each, for the user
};

// "frame_000042": the frame's position in the file, so that names do not
// depend on --frames.
std::string ArisFrameName(int64_t position);

// Range window of a frame's un-resampled image, in FORMAT.md's pixel-centre
// convention: sample i lies at WindowStart + i·L and is the centre of row i,
// so range_min = WindowStart − L/2 and range_max = range_min + samples·L.
void ArisRangeWindow(const ArisFrameHeader& header, double* range_min_m,
                     double* range_max_m);

// Resamples rows along range to `range_bins` rows over the same
// [range_min, range_max] (row k's centre maps to source row
// (k + 0.5)·H/N − 0.5), with the shared bilinear sampler; columns unchanged.
Image ResampleRangeBins(const Image& image, int range_bins);

// Every check, no output. Errors are one line naming the file, the frame and
// the field (or the option).
bool PlanArisImport(const std::string& input, const ArisImportOptions& options,
                    ArisImportPlan* plan, std::string* error);

// Writes `output` (which must be missing or empty): images/NAME.png (16-bit,
// value = sample·257, i.e. intensity sample/255 exactly when not resampled),
// preview/NAME.png, aris_frames.csv, then sonar.json and frames.csv last, so
// that an interrupted import is not a loadable sequence. On failure the
// files written so far are removed.
bool WriteArisImport(const ArisImportPlan& plan,
                     const ArisImportOptions& options,
                     const std::string& output, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_ARIS_ARIS_IMPORT_H_
