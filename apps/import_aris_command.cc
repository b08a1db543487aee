// fls3d import-aris: converts a Sound Metrics ARIS recording into a sequence
// folder (FORMAT.md; mapping and extensions in docs/aris_import.md). The work
// lives in aris/aris_import.h; this file parses flags and reports.
#include <gflags/gflags.h>

#include <charconv>
#include <cstdio>
#include <iostream>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/model_flag.h"
#include "aris/aris_import.h"

DEFINE_string(input, "", "The .aris recording to import.");
DEFINE_int32(range_bins, 0,
             "Resample each beam to this many range bins over the same range "
             "window (e.g. 512); 0 = one bin per ARIS sample.");
DEFINE_string(frames, "",
              "Half-open range a:b of frame positions to import (a: or :b "
              "allowed); empty = every complete frame.");
DEFINE_string(poses, "",
              "TUM trajectory (timestamp tx ty tz qx qy qz qw, seconds) of the "
              "sonar, matched to FrameTime by nearest timestamp; empty = "
              "identity placeholder poses.");
DEFINE_double(pose_tolerance_s, 0.05,
              "Largest |FrameTime - pose timestamp| accepted by --poses [s].");
DEFINE_string(beam_table, "",
              "Beam table CSV (beam,center_deg,left_deg,right_deg); empty = "
              "the built-in Sound Metrics table for the beam count.");
DEFINE_double(elevation_aperture_deg, 0.0,
              "Elevation aperture [deg]; 0 = the model's (14 for ARIS "
              "1200/1800/3000 with the standard lens).");
DEFINE_int32(preview_width_px, 512,
             "Width of the fan-shaped preview/NAME.png pictures; 0 = none.");

namespace fls3d {
namespace {

constexpr char kName[] = "import-aris";

bool ParseIndex(const std::string& text, int64_t* value) {
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, *value);
  return result.ec == std::errc() && result.ptr == end && *value >= 0;
}

// "a:b", "a:", ":b" -> [a, b), b = -1 for the end of the file.
bool ParseFrames(const std::string& text, ArisImportOptions* options,
                 std::string* error) {
  if (text.empty()) return true;
  const size_t colon = text.find(':');
  const std::string a = text.substr(0, colon);
  const std::string b =
      colon == std::string::npos ? std::string("?") : text.substr(colon + 1);
  if ((!a.empty() && !ParseIndex(a, &options->begin_frame)) ||
      (!b.empty() && !ParseIndex(b, &options->end_frame))) {
    *error = "--frames '" + text + "': expected a:b (half-open, a: or :b)";
    return false;
  }
  return true;
}

bool OptionsFromFlags(ArisImportOptions* options, std::string* error) {
  if (FLAGS_input.empty()) {
    *error = "--input FILE.aris is required";
    return false;
  }
  if (FLAGS_output.empty()) {
    *error = "--output SEQ is required";
    return false;
  }
  options->range_bins = FLAGS_range_bins;
  options->poses_path = FLAGS_poses;
  options->pose_tolerance_s = FLAGS_pose_tolerance_s;
  options->beam_table_path = FLAGS_beam_table;
  options->elevation_aperture_deg = FLAGS_elevation_aperture_deg;
  options->model = FLAGS_model;
  options->preview_width_px = FLAGS_preview_width_px;
  return ParseFrames(FLAGS_frames, options, error) && options->Check(error);
}

void Report(const ArisImportPlan& plan) {
  const ArisFrameHeader& first = plan.frames.front();
  char line[512];
  std::snprintf(
      line, sizeof(line),
      "fls3d %s: %s: %s, PingMode %u, %d beams, %d samples per beam; "
      "%zu of %lld frames imported (frames %lld:%lld)\n"
      "  samples %.4f .. %.4f m (window start %.4f m, sample %.6f m, "
      "SoundSpeed %.2f m/s); sonar.json range %.4f .. %.4f m in %d bins\n"
      "  azimuth %.4f .. %.4f deg (fov %.4f) from %s; elevation aperture "
      "%g deg\n",
      kName, plan.file.path.c_str(), ArisModelName(plan.model).c_str(),
      plan.file.ping_mode, plan.file.num_beams, plan.file.samples_per_beam,
      plan.frames.size(), static_cast<long long>(plan.file.num_frames),
      static_cast<long long>(first.position),
      static_cast<long long>(plan.frames.back().position + 1),
      first.window_start_m(),
      first.window_start_m() +
          (plan.file.samples_per_beam - 1) * first.sample_length_m(),
      first.window_start_m(), first.sample_length_m(), first.sound_speed_mps,
      plan.sonar.range_min_m, plan.sonar.range_max_m, plan.sonar.num_range_bins,
      plan.sonar.beam_angles_deg.front(), plan.sonar.beam_angles_deg.back(),
      plan.sonar.azimuth_fov_deg, plan.beam_table_source.c_str(),
      plan.sonar.elevation_aperture_deg);
  std::cout << line;
}

}  // namespace

int RunImportAris(int /*argc*/, char** /*argv*/) {
  ArisImportOptions options;
  std::string error;
  if (!OptionsFromFlags(&options, &error)) return ReportError(kName, error);
  ArisImportPlan plan;
  if (!PlanArisImport(FLAGS_input, options, &plan, &error)) {
    return ReportError(kName, error);
  }
  if (!WriteArisImport(plan, options, FLAGS_output, &error)) {
    return ReportError(kName, error);
  }
  for (const std::string& warning : plan.warnings) {
    std::cerr << "fls3d " << kName << ": warning: " << warning << std::endl;
  }
  Report(plan);
  std::cout << "fls3d " << kName << ": wrote " << plan.frames.size()
            << " frames to " << FLAGS_output << "\n";
  return 0;
}

}  // namespace fls3d
