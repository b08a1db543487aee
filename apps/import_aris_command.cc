// fls3d import-aris: converts a Sound Metrics ARIS recording into a sequence
// folder (FORMAT.md; mapping and extensions in docs/aris_import.md). The work
// lives in aris/aris_import.h; this file parses flags and reports.
#include <gflags/gflags.h>

#include <cstdio>
#include <iostream>

#include "apps/command.h"
#include "apps/flag_options.h"
#include "apps/flags.h"
#include "aris/aris_import.h"

namespace fls3d {
namespace {

constexpr char kName[] = "import-aris";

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
  if (!ArisImportOptionsFromFlags(&options, &error))
    return ReportError(kName, error);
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
