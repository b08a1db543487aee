#include "io/sequence.h"

#include <sys/stat.h>

#include <filesystem>

#include "io/atomic_file.h"
#include "io/elevation_map.h"
#include "io/npy_file.h"
#include "io/png_image.h"
#include "io/sonar_json.h"
#include "io/surface_ply.h"

namespace fls3d {
namespace {

bool FileExists(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0;
}

bool IsFolder(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

std::string SizeText(int rows, int cols) {
  return std::to_string(rows) + " x " + std::to_string(cols) + " (rows x cols)";
}

bool CheckName(const Sequence& sequence, const std::string& name,
               std::string* error) {
  if (sequence.FrameIndex(name) >= 0) return true;
  *error =
      JoinPath(sequence.root, "frames.csv") + ": no frame named '" + name + "'";
  return false;
}

}  // namespace

int Sequence::FrameIndex(const std::string& name) const {
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string Sequence::ImagePath(const std::string& name) const {
  return JoinPath(JoinPath(root, "images"), name + ".png");
}

std::string Sequence::MaskPath(const std::string& name) const {
  return JoinPath(JoinPath(root, "masks"), name + ".png");
}

std::string Sequence::ElevationPath(const std::string& name) const {
  return JoinPath(JoinPath(root, "elevation"), name + ".npy");
}

std::string Sequence::SurfacePath(const std::string& name) const {
  return JoinPath(JoinPath(root, "surface"), name + ".ply");
}

bool LoadSequence(const std::string& root, Sequence* sequence,
                  std::string* error) {
  if (!IsFolder(root)) {
    *error = root + ": not a sequence folder (no such folder)";
    return false;
  }
  Sequence result;
  result.root = root;
  if (!ReadSonarJson(JoinPath(root, "sonar.json"), &result.sonar, error) ||
      !ReadFramesCsv(JoinPath(root, "frames.csv"), &result.frames, error)) {
    return false;
  }
  const std::string triplets_path = JoinPath(root, "triplets.csv");
  if (FileExists(triplets_path)) {
    if (!ReadTripletsCsv(triplets_path, result.frames, &result.triplets,
                         error)) {
      return false;
    }
  } else {
    result.triplets = DefaultTriplets(result.frames);
  }
  const std::string true_frames_path = JoinPath(root, "frames_true.csv");
  if (FileExists(true_frames_path) &&
      !ReadFramesCsv(true_frames_path, &result.true_frames, error)) {
    return false;
  }
  *sequence = std::move(result);
  return true;
}

bool SelectTriplets(const Sequence& sequence, const std::string& frame,
                    std::vector<Triplet>* triplets, std::string* error) {
  if (frame.empty()) {
    if (sequence.triplets.empty()) {
      *error = sequence.root +
               ": no triplets (triplets.csv is empty, or frames.csv has "
               "fewer than 3 frames)";
      return false;
    }
    *triplets = sequence.triplets;
    return true;
  }
  if (!CheckName(sequence, frame, error)) return false;
  for (const Triplet& triplet : sequence.triplets) {
    if (triplet.target == frame) {
      *triplets = {triplet};
      return true;
    }
  }
  *error = sequence.root + ": frame '" + frame +
           "' is not the target of any triplet (it needs a neighbour on both "
           "sides in frames.csv, or a row in triplets.csv)";
  return false;
}

bool LoadImage(const Sequence& sequence, const std::string& name, Image* image,
               std::string* error) {
  if (!CheckName(sequence, name, error)) return false;
  const std::string path = sequence.ImagePath(name);
  Image result;
  if (!ReadPngImage(path, 0, 0, &result, error)) return false;
  if (result.rows() != sequence.sonar.num_range_bins ||
      result.cols() != sequence.sonar.num_beams) {
    *error = path + ": image is " + SizeText(result.rows(), result.cols()) +
             ", but " + JoinPath(sequence.root, "sonar.json") + " says " +
             SizeText(sequence.sonar.num_range_bins, sequence.sonar.num_beams);
    return false;
  }
  *image = std::move(result);
  return true;
}

bool LoadMask(const Sequence& sequence, const std::string& name,
              const Image& image, Mask* mask, std::string* error) {
  if (!CheckName(sequence, name, error)) return false;
  const int rows = sequence.sonar.num_range_bins;
  const int cols = sequence.sonar.num_beams;
  const std::string path = sequence.MaskPath(name);
  if (FileExists(path)) return ReadPngMask(path, rows, cols, mask, error);
  if (image.rows() != rows || image.cols() != cols) {
    *error = sequence.ImagePath(name) + ": image is " +
             SizeText(image.rows(), image.cols()) + ", expected " +
             SizeText(rows, cols) + " to derive the mask";
    return false;
  }
  *mask = Mask(rows, cols);
  for (size_t i = 0; i < image.size(); ++i) {
    (*mask)[i] = image.data()[i] > kDefaultMaskThreshold ? 1 : 0;
  }
  return true;
}

bool LoadGroundTruthElevation(const Sequence& sequence, const std::string& name,
                              Image* elevation, bool* present,
                              std::string* error) {
  if (!CheckName(sequence, name, error)) return false;
  const std::string path = sequence.ElevationPath(name);
  *present = false;
  *elevation = Image();
  if (!FileExists(path)) return true;
  if (!ReadElevationMap(path, sequence.sonar, elevation, error)) return false;
  *present = true;
  return true;
}

bool LoadGroundTruthSurface(const Sequence& sequence, const std::string& name,
                            SurfacePolylines* surface, bool* present,
                            std::string* error) {
  if (!CheckName(sequence, name, error)) return false;
  const std::string path = sequence.SurfacePath(name);
  *present = false;
  *surface = SurfacePolylines();
  if (!FileExists(path)) return true;
  if (!ReadSurfacePly(path, 2.0 * sequence.sonar.range_max_m, surface, error)) {
    return false;
  }
  *present = true;
  return true;
}

bool WriteSequenceMetadata(const std::string& root, const SonarGeometry& sonar,
                           const std::vector<FramePose>& frames,
                           const std::vector<Triplet>& triplets,
                           std::string* error) {
  for (const char* folder : {"", "images", "masks", "elevation"}) {
    if (!MakeDirectories(JoinPath(root, folder), error)) return false;
  }
  AtomicFileGroup group;  // sonar.json, frames.csv, triplets.csv together
  if (!WriteSonarJson(JoinPath(root, "sonar.json"), sonar, error) ||
      !WriteFramesCsv(JoinPath(root, "frames.csv"), frames, error)) {
    return false;
  }
  const std::string triplets_path = JoinPath(root, "triplets.csv");
  if (!triplets.empty()) {
    return WriteTripletsCsv(triplets_path, triplets, error) &&
           group.Commit(error);
  }
  if (!group.Commit(error)) return false;
  // No triplets means FORMAT.md's default ones: a triplets.csv left by an
  // earlier write would silently override them, so it goes.
  std::error_code ec;
  std::filesystem::remove(triplets_path, ec);
  if (ec) {
    *error = triplets_path + ": cannot remove stale file: " + ec.message();
    return false;
  }
  return true;
}

bool WriteFrame(const std::string& root, const std::string& name,
                const Image& image, const Mask* mask, const Image* elevation,
                std::string* error) {
  std::string name_error;
  if (!CheckFrameName(name, &name_error)) {
    *error = root + ": " + name_error;
    return false;
  }
  Sequence layout;
  layout.root = root;
  AtomicFileGroup group;  // image, mask and truth of the frame together
  if (!MakeDirectories(JoinPath(root, "images"), error) ||
      !WritePngImage(layout.ImagePath(name), image, 16, error)) {
    return false;
  }
  if (mask != nullptr) {
    if (!mask->SameShape(image.rows(), image.cols())) {
      *error = layout.MaskPath(name) + ": mask is " +
               SizeText(mask->rows(), mask->cols()) + ", image is " +
               SizeText(image.rows(), image.cols());
      return false;
    }
    if (!MakeDirectories(JoinPath(root, "masks"), error) ||
        !WritePngMask(layout.MaskPath(name), *mask, error)) {
      return false;
    }
  }
  if (elevation != nullptr) {
    if (elevation->rows() != image.rows() ||
        elevation->cols() != image.cols()) {
      *error = layout.ElevationPath(name) + ": elevation is " +
               SizeText(elevation->rows(), elevation->cols()) + ", image is " +
               SizeText(image.rows(), image.cols());
      return false;
    }
    if (!MakeDirectories(JoinPath(root, "elevation"), error) ||
        !WriteNpyFloat32(layout.ElevationPath(name), *elevation, error)) {
      return false;
    }
  }
  return group.Commit(error);
}

}  // namespace fls3d
