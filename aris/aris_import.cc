#include "aris/aris_import.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "aris/tum_poses.h"
#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "io/pictures.h"
#include "io/sequence.h"
#include "solver/bilinear_sampler.h"

namespace fls3d {
namespace {

// Selected frames must share one range window (one sonar.json). SoundSpeed
// may drift slightly within a recording; a drift that moves the far edge by
// less than this fraction of a sample is accepted (frame 0 of the selection
// defines the window).
constexpr double kWindowToleranceSamples = 0.25;

std::string FormatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

bool ChooseBeamTable(const ArisImportOptions& options, int num_beams,
                     ArisBeamTable* table, std::string* error) {
  if (options.beam_table_path.empty()) {
    return BuiltInArisBeamTable(num_beams, table, error);
  }
  return ReadArisBeamTable(options.beam_table_path, table, error);
}

bool ChooseModel(const ArisImportOptions& options, const ArisFile& file,
                 ArisModel* model, std::string* error) {
  if (options.model.empty()) {
    *model = ArisModelFromBeams(file.num_beams);
    return true;
  }
  if (!ParseArisModel(options.model, model)) {
    *error = "--model: '" + options.model +
             "' is not an ARIS model (1200, 1800 or 3000)";
    return false;
  }
  if (!ArisModelHasBeams(*model, file.num_beams)) {
    *error = file.path + ": frame 0: PingMode " +
             std::to_string(file.ping_mode) + " (" +
             std::to_string(file.num_beams) + " beams) is not a mode of the " +
             ArisModelName(*model) + " given by --model";
    return false;
  }
  return true;
}

// Checks that frame `h` has the window of `first`, naming the field that
// changed.
bool SameWindow(const ArisFile& file, const ArisFrameHeader& first,
                const ArisFrameHeader& h, std::string* error) {
  const std::string prefix =
      file.path + ": frame " + std::to_string(h.position) + ": ";
  const std::string advice =
      " (one sequence has one range window; select "
      "frames with --frames)";
  if (h.sample_start_delay_us != first.sample_start_delay_us) {
    *error = prefix + "SampleStartDelay " +
             std::to_string(h.sample_start_delay_us) +
             " us differs from frame " + std::to_string(first.position) +
             "'s " + std::to_string(first.sample_start_delay_us) + advice;
    return false;
  }
  if (h.sample_period_us != first.sample_period_us) {
    *error = prefix + "SamplePeriod " + std::to_string(h.sample_period_us) +
             " us differs from frame " + std::to_string(first.position) +
             "'s " + std::to_string(first.sample_period_us) + advice;
    return false;
  }
  double min0, max0, min1, max1;
  ArisRangeWindow(first, &min0, &max0);
  ArisRangeWindow(h, &min1, &max1);
  if (std::abs(max1 - max0) >
      kWindowToleranceSamples * first.sample_length_m()) {
    *error = prefix + "SoundSpeed " + FormatNumber(h.sound_speed_mps) +
             " m/s moves the far range edge to " + FormatNumber(max1) +
             " m from frame " + std::to_string(first.position) + "'s " +
             FormatNumber(max0) + " m" + advice;
    return false;
  }
  return true;
}

bool MatchPoses(const ArisImportOptions& options, ArisImportPlan* plan,
                std::string* error) {
  plan->poses.clear();
  for (const ArisFrameHeader& h : plan->frames) {
    plan->poses.push_back(FramePose{ArisFrameName(h.position), Rigid3d()});
  }
  plan->placeholder_poses = options.poses_path.empty();
  if (plan->placeholder_poses) return true;
  std::vector<TimedPose> poses;
  if (!ReadTumPoses(options.poses_path, &poses, error)) return false;
  for (size_t k = 0; k < plan->frames.size(); ++k) {
    const double t = plan->frames[k].frame_time_s();
    const int i = NearestPose(poses, t, options.pose_tolerance_s);
    if (i < 0) {
      const int nearest = NearestPose(poses, t, INFINITY);
      char buffer[256];
      std::snprintf(buffer, sizeof(buffer),
                    "no pose within %g s of frame %s (FrameTime %.6f s; the "
                    "nearest pose is at %.6f s)",
                    options.pose_tolerance_s, plan->poses[k].name.c_str(), t,
                    poses[nearest].time_s);
      *error = options.poses_path + ": " + buffer;
      return false;
    }
    plan->poses[k].world_from_sonar = poses[i].world_from_sonar;
  }
  return true;
}

std::string ArisFramesCsv(const ArisImportPlan& plan) {
  using csv::FormatDouble;
  using csv::FormatFloat;
  std::string text =
      "name,frame_index,time_s,depth_m,pitch_deg,roll_deg,heading_deg,"
      "sonar_pan_deg,sonar_tilt_deg,sonar_roll_deg\n";
  for (size_t k = 0; k < plan.frames.size(); ++k) {
    const ArisFrameHeader& h = plan.frames[k];
    text += csv::CsvField(plan.poses[k].name) + "," +
            std::to_string(h.frame_index) + "," +
            FormatDouble(h.frame_time_s());
    for (float v : {h.depth_m, h.pitch_deg, h.roll_deg, h.heading_deg,
                    h.sonar_pan_deg, h.sonar_tilt_deg, h.sonar_roll_deg}) {
      text += "," + FormatFloat(v);
    }
    text += "\n";
  }
  return text;
}

bool IsMissingOrEmptyFolder(const std::string& path, std::string* error) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return true;
  if (!std::filesystem::is_directory(path, ec)) {
    *error = "--output " + path + ": exists and is not a folder";
    return false;
  }
  if (!std::filesystem::is_empty(path, ec)) {
    *error = "--output " + path +
             ": folder is not empty (import into a new or empty folder)";
    return false;
  }
  return true;
}

// Removes what a failed import wrote (the folder was missing or empty).
void RemoveOutputs(const std::vector<std::string>& files,
                   const std::vector<std::string>& folders) {
  std::error_code ec;
  for (const std::string& file : files) std::filesystem::remove(file, ec);
  for (auto it = folders.rbegin(); it != folders.rend(); ++it) {
    if (std::filesystem::is_empty(*it, ec)) std::filesystem::remove(*it, ec);
  }
}

}  // namespace

bool ArisImportOptions::Check(std::string* error) const {
  if (range_bins != 0 && (range_bins < 2 || range_bins > kMaxRangeBins)) {
    *error = "--range-bins " + std::to_string(range_bins) +
             ": must be 0 (keep the samples) or in [2, " +
             std::to_string(kMaxRangeBins) + "]";
    return false;
  }
  if (begin_frame < 0 || (end_frame >= 0 && end_frame <= begin_frame)) {
    *error = "--frames " + std::to_string(begin_frame) + ":" +
             (end_frame < 0 ? std::string() : std::to_string(end_frame)) +
             ": needs 0 <= a < b";
    return false;
  }
  if (!std::isfinite(pose_tolerance_s) || pose_tolerance_s < 0.0) {
    *error = "--pose-tolerance-s " + FormatNumber(pose_tolerance_s) +
             ": must be a finite number >= 0";
    return false;
  }
  if (!std::isfinite(elevation_aperture_deg) ||
      (elevation_aperture_deg != 0.0 &&
       (elevation_aperture_deg <= 0.0 || elevation_aperture_deg >= 90.0))) {
    *error = "--elevation-aperture-deg " +
             FormatNumber(elevation_aperture_deg) +
             ": must be in (0, 90), or 0 for the model's aperture";
    return false;
  }
  if (preview_width_px != 0 &&
      (preview_width_px < 16 || preview_width_px > 8192)) {
    *error = "--preview-width-px " + std::to_string(preview_width_px) +
             ": must be 0 (no previews) or in [16, 8192]";
    return false;
  }
  return true;
}

std::string ArisFrameName(int64_t position) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "frame_%06lld",
                static_cast<long long>(position));
  return buffer;
}

void ArisRangeWindow(const ArisFrameHeader& header, double* range_min_m,
                     double* range_max_m) {
  const double length = header.sample_length_m();
  *range_min_m = header.window_start_m() - 0.5 * length;
  *range_max_m = *range_min_m + header.samples_per_beam * length;
}

Image ResampleRangeBins(const Image& image, int range_bins) {
  Image result(range_bins, image.cols());
  const double scale = static_cast<double>(image.rows()) / range_bins;
  for (int k = 0; k < range_bins; ++k) {
    const double source_row = (k + 0.5) * scale - 0.5;
    for (int j = 0; j < image.cols(); ++j) {
      result(k, j) = static_cast<float>(
          SampleBilinear(image, source_row, static_cast<double>(j)));
    }
  }
  return result;
}

bool PlanArisImport(const std::string& input, const ArisImportOptions& options,
                    ArisImportPlan* plan, std::string* error) {
  if (!options.Check(error)) return false;
  ArisImportPlan p;
  if (!OpenArisFile(input, &p.file, error)) return false;
  const ArisFile& file = p.file;
  if (file.truncated_last_frame) {
    p.warnings.push_back(
        input + ": frame " + std::to_string(file.num_frames) +
        " is truncated (" + std::to_string(file.trailing_bytes) + " of " +
        std::to_string(file.frame_bytes) + " bytes) and was skipped");
  }
  const int64_t end =
      options.end_frame < 0 ? file.num_frames : options.end_frame;
  if (end > file.num_frames || options.begin_frame >= end) {
    *error = "--frames " + std::to_string(options.begin_frame) + ":" +
             std::to_string(end) + ": " + input + " has " +
             std::to_string(file.num_frames) +
             " complete frames (0:" + std::to_string(file.num_frames) + ")";
    return false;
  }
  for (int64_t position = options.begin_frame; position < end; ++position) {
    ArisFrameHeader h;
    if (!ReadArisFrameHeader(file, position, &h, error)) return false;
    if (!p.frames.empty() && !SameWindow(file, p.frames.front(), h, error)) {
      return false;
    }
    p.frames.push_back(h);
  }
  const ArisFrameHeader& first = p.frames.front();
  if (first.large_lens != 0) {
    p.warnings.push_back(
        input + ": LargeLens is " + std::to_string(first.large_lens) +
        "; the beam table and aperture assume the standard lens (pass "
        "--beam-table and --elevation-aperture-deg if a telephoto lens was "
        "fitted)");
  }

  if (!ChooseModel(options, file, &p.model, error)) return false;
  ArisBeamTable table;
  if (!ChooseBeamTable(options, file.num_beams, &table, error)) return false;
  p.beam_table_source = table.source;
  SonarGeometry& sonar = p.sonar;
  if (!ApplyArisBeamTable(table, file.num_beams, &sonar, error)) return false;
  ArisRangeWindow(first, &sonar.range_min_m, &sonar.range_max_m);
  if (!(sonar.range_min_m > 0.0)) {
    *error = input + ": frame " + std::to_string(first.position) +
             ": SampleStartDelay " +
             std::to_string(first.sample_start_delay_us) +
             " us puts the near edge of the first range bin at " +
             FormatNumber(sonar.range_min_m) + " m (must be > 0)";
    return false;
  }
  sonar.num_range_bins =
      options.range_bins > 0 ? options.range_bins : file.samples_per_beam;
  sonar.elevation_aperture_deg = options.elevation_aperture_deg > 0.0
                                     ? options.elevation_aperture_deg
                                     : ArisElevationApertureDeg(p.model);
  std::string check_error;
  if (!sonar.Check(&check_error)) {
    *error = input + ": the sonar geometry is invalid: " + check_error;
    return false;
  }
  if (!MatchPoses(options, &p, error)) return false;
  if (p.placeholder_poses) {
    p.warnings.push_back(
        "frames.csv holds identity placeholder poses: solving for elevation "
        "needs real poses (pass --poses with a TUM trajectory of the sonar)");
  }
  *plan = std::move(p);
  return true;
}

bool WriteArisImport(const ArisImportPlan& plan,
                     const ArisImportOptions& options,
                     const std::string& output, std::string* error) {
  if (!IsMissingOrEmptyFolder(output, error)) return false;
  std::vector<std::string> folders;
  std::vector<std::string> files;
  auto fail = [&]() {
    RemoveOutputs(files, folders);
    return false;
  };
  std::error_code ec;
  const bool existed = std::filesystem::exists(output, ec);
  if (!existed) folders.push_back(output);
  const std::string images = JoinPath(output, "images");
  const std::string previews = JoinPath(output, "preview");
  folders.push_back(images);
  if (options.preview_width_px > 0) folders.push_back(previews);
  for (const std::string& folder : folders) {
    if (!MakeDirectories(folder, error)) return fail();
  }

  const SonarModel model(plan.sonar);
  for (size_t k = 0; k < plan.frames.size(); ++k) {
    const std::string& name = plan.poses[k].name;
    Image image;
    if (!ReadArisFrameImage(plan.file, plan.frames[k].position, &image,
                            error)) {
      return fail();
    }
    if (image.rows() != plan.sonar.num_range_bins) {
      image = ResampleRangeBins(image, plan.sonar.num_range_bins);
    }
    files.push_back(JoinPath(images, name + ".png"));
    if (!WriteFrame(output, name, image, nullptr, nullptr, error)) {
      return fail();
    }
    if (options.preview_width_px > 0) {
      const Image fan = FanView(model, image, options.preview_width_px);
      files.push_back(JoinPath(previews, name + ".png"));
      if (!WritePicture(files.back(), GreyPicture(fan), error)) return fail();
    }
  }
  files.push_back(JoinPath(output, "aris_frames.csv"));
  if (!WriteFileAtomically(files.back(), ArisFramesCsv(plan), error)) {
    return fail();
  }
  files.push_back(JoinPath(output, "sonar.json"));
  files.push_back(JoinPath(output, "frames.csv"));
  files.push_back(JoinPath(output, "triplets.csv"));
  // WriteSequenceMetadata also creates the (empty) optional folders.
  folders.push_back(JoinPath(output, "masks"));
  folders.push_back(JoinPath(output, "elevation"));
  if (!WriteSequenceMetadata(output, plan.sonar, plan.poses, {}, error)) {
    return fail();
  }
  return true;
}

}  // namespace fls3d
