// A sequence folder (FORMAT.md):
//   SEQ/sonar.json, frames.csv, images/NAME.png, masks/NAME.png (optional),
//   elevation/NAME.npy (optional), triplets.csv (optional).
#ifndef FLS3D_IO_SEQUENCE_H_
#define FLS3D_IO_SEQUENCE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "eval/surface_polylines.h"
#include "io/frames_csv.h"
#include "io/triplets_csv.h"
#include "solver/image.h"
#include "solver/mask.h"
#include "solver/sonar_model.h"

namespace fls3d {

// Without masks/NAME.png, a pixel is signal when its intensity exceeds this
// threshold (documented in docs/format_extensions.md).
constexpr double kDefaultMaskThreshold = 0.01;

struct Sequence {
  std::string root;               // the folder
  SonarGeometry sonar;            // sonar.json
  std::vector<FramePose> frames;  // frames.csv, in time order
  std::vector<Triplet> triplets;  // triplets.csv, or the default triplets
  // frames_true.csv (docs/format_extensions.md: a simulated sequence's true
  // poses under navigation noise), empty when absent.
  std::vector<FramePose> true_frames;

  // Index of a frame by name, or -1.
  int FrameIndex(const std::string& name) const;
  std::string ImagePath(const std::string& name) const;
  std::string MaskPath(const std::string& name) const;
  std::string ElevationPath(const std::string& name) const;
  // surface/NAME.ply (docs/format_extensions.md).
  std::string SurfacePath(const std::string& name) const;
};

// Reads sonar.json, frames.csv and triplets.csv (or derives the default
// triplets). Images are not read here. Errors name the file.
bool LoadSequence(const std::string& root, Sequence* sequence,
                  std::string* error);

// The triplets to process: all of them when `frame` is empty (an error when
// the sequence has none), else the one whose target is `frame` (error naming
// the frame when there is none).
bool SelectTriplets(const Sequence& sequence, const std::string& frame,
                    std::vector<Triplet>* triplets, std::string* error);

// images/NAME.png, checked against sonar.json's size.
bool LoadImage(const Sequence& sequence, const std::string& name, Image* image,
               std::string* error);
// masks/NAME.png when present, else intensity > kDefaultMaskThreshold.
bool LoadMask(const Sequence& sequence, const std::string& name,
              const Image& image, Mask* mask, std::string* error);
// elevation/NAME.npy when present (`*present` = true), else `*present` =
// false and `elevation` is left empty. A present but malformed file is an
// error.
bool LoadGroundTruthElevation(const Sequence& sequence, const std::string& name,
                              Image* elevation, bool* present,
                              std::string* error);
// The dense ground-truth surface surface/NAME.ply (io/surface_ply.h) when it
// exists (*present = true); its vertices may lie at most twice range_max_m
// from the sonar.
bool LoadGroundTruthSurface(const Sequence& sequence, const std::string& name,
                            SurfacePolylines* surface, bool* present,
                            std::string* error);

// Writers used by the simulator and importers. WriteSequenceMetadata creates
// the folder layout and writes sonar.json, frames.csv and (when non-empty)
// triplets.csv; WriteFrame writes images/NAME.png (16-bit) and, when given,
// masks/NAME.png and elevation/NAME.npy. All writes are atomic.
bool WriteSequenceMetadata(const std::string& root, const SonarGeometry& sonar,
                           const std::vector<FramePose>& frames,
                           const std::vector<Triplet>& triplets,
                           std::string* error);
bool WriteFrame(const std::string& root, const std::string& name,
                const Image& image, const Mask* mask, const Image* elevation,
                std::string* error);

}  // namespace fls3d

#endif  // FLS3D_IO_SEQUENCE_H_
