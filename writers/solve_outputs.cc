#include "writers/solve_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/atomic_file.h"
#include "io/motion_json.h"
#include "io/npy_file.h"
#include "io/pictures.h"

namespace fls3d {

std::string SolveReportJson(const std::string& name,
                            const SolveSummary& summary,
                            const ElevationSolution& solution,
                            const ElevationErrorStats* truth) {
  nlohmann::ordered_json j;
  j["frame"] = name;
  j["usable"] = summary.usable;
  j["termination"] = summary.termination;
  j["message"] = summary.message;
  j["initial_cost"] = summary.initial_cost;
  j["final_cost"] = summary.final_cost;
  j["costs"] = {{"photometric", summary.photometric_cost},
                {"ssim", summary.ssim_cost},
                {"smoothness", summary.smoothness_cost}};
  j["iterations"] = summary.iterations;
  j["wall_time_s"] = summary.total_seconds;
  j["timings_s"] = {{"sweep", summary.sweep_seconds},
                    {"setup", summary.setup_seconds},
                    {"refine", summary.refine_seconds},
                    {"jacobian_evaluation", summary.jacobian_seconds},
                    {"linear_solver", summary.linear_solver_seconds}};
  // How well the photometric model explains the data at the solution
  // (solver/photometric_fit.h; docs/format_extensions.md).
  j["fit"] = {{"num_pixels", summary.fit.num_pixels},
              {"residual_scale", summary.fit.residual_scale},
              {"noise_floor", summary.fit.noise_floor},
              {"scale_ratio", summary.fit.scale_ratio},
              {"flat_share", summary.fit.flat_share},
              {"poor", summary.fit.poor}};
  j["num_parameters"] = summary.num_parameters;
  j["num_residual_blocks"] = summary.num_residual_blocks;
  j["pixels"] = {{"mask", solution.num_mask_pixels},
                 {"solved", solution.num_solved_pixels},
                 {"unseen", solution.num_unseen_pixels}};
  // Coarser pyramid levels that failed (solver/elevation_solver.h).
  j["failed_pyramid_levels"] = summary.failed_pyramid_levels;
  if (!solution.source_from_target.empty()) {
    j["refined_motions"] = RefinedMotionsJson(solution);
  }
  if (truth != nullptr) {
    // An error over no pixel is undefined: null, never 0 (issue 21, case 10).
    auto defined = [&](double v) {
      return truth->num_pixels > 0 ? nlohmann::ordered_json(v)
                                   : nlohmann::ordered_json();
    };
    j["ground_truth"] = {
        {"num_pixels", truth->num_pixels},
        {"num_truth_pixels", truth->num_truth_pixels},
        {"mae_rad", defined(truth->mae_rad)},
        {"median_abs_error_rad", defined(truth->median_abs_error_rad)}};
  }
  return j.dump(2) + "\n";
}

std::string SolvedPointCloudPly(const SonarModel& sonar, const Image& target,
                                const ElevationSolution& solution) {
  std::string body;
  int count = 0;
  for (int i = 0; i < sonar.rows(); ++i) {
    for (int j = 0; j < sonar.cols(); ++j) {
      const float phi = solution.elevation_rad(i, j);
      if (!std::isfinite(phi)) continue;
      const Eigen::Vector3d p =
          PointFromPolar(sonar.RangeOfRow(double(i)),
                         sonar.AzimuthOfCol(double(j)), double(phi));
      const float xyz[3] = {float(p.x()), float(p.y()), float(p.z())};
      const uint8_t grey = static_cast<uint8_t>(std::lround(
          255.0 * std::min(std::max(double(target(i, j)), 0.0), 1.0)));
      char bytes[15];
      std::memcpy(bytes, xyz, 12);  // x86-64 and ARM64 are little-endian
      bytes[12] = bytes[13] = bytes[14] = static_cast<char>(grey);
      body.append(bytes, 15);
      ++count;
    }
  }
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\n"
         << "comment fls3d solved elevation, sonar frame (x forward, y "
            "positive azimuth, z = x cross y), metres\n"
         << "element vertex " << count << "\n"
         << "property float x\nproperty float y\nproperty float z\n"
         << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
         << "end_header\n";
  return header.str() + body;
}

bool WriteSolveOutputs(const std::string& folder, const std::string& name,
                       const SonarModel& sonar, const Image& target,
                       const ElevationSolution& solution,
                       const SolveSummary& summary, const Image* truth,
                       std::string* error) {
  ElevationErrorStats stats;
  if (truth != nullptr)
    stats = CompareElevation(solution.elevation_rad, *truth);
  const double bound = sonar.max_elevation_rad();
  const int fan_width = 2 * sonar.cols() + 64;
  std::vector<Picture> pictures = {
      GreyPicture(target),
      ColourPicture(solution.elevation_rad, -bound, bound, "rad"),
      GreyPicture(FanView(sonar, target, fan_width)),
      ColourPicture(FanView(sonar, solution.elevation_rad, fan_width), -bound,
                    bound, "rad")};
  std::vector<std::string> titles = {"target", "elevation", "target (fan)",
                                     "elevation (fan)"};
  if (truth != nullptr) {
    Image abs_error(sonar.rows(), sonar.cols(), std::nanf(""));
    for (size_t p = 0; p < abs_error.size(); ++p) {
      abs_error.data()[p] =
          std::abs(solution.elevation_rad.data()[p] - truth->data()[p]);
    }
    const double top = std::max(0.02, 2.0 * stats.median_abs_error_rad);
    pictures.insert(pictures.begin() + 2,
                    ColourPicture(abs_error, 0.0, top, "rad"));
    titles.insert(titles.begin() + 2, "|error|");
    pictures.push_back(
        ColourPicture(FanView(sonar, abs_error, fan_width), 0.0, top, "rad"));
    titles.push_back("|error| (fan)");
  }
  // The report, written last, is the file that says the set is complete.
  AtomicFileGroup group;
  return WriteNpyFloat32(JoinPath(folder, name + ".elevation.npy"),
                         solution.elevation_rad, error) &&
         WriteFileAtomically(JoinPath(folder, name + ".ply"),
                             SolvedPointCloudPly(sonar, target, solution),
                             error) &&
         WritePicture(JoinPath(folder, name + ".solve.png"),
                      Montage(pictures, titles), error) &&
         WriteFileAtomically(
             JoinPath(folder, name + ".report.json"),
             SolveReportJson(name, summary, solution,
                             truth != nullptr ? &stats : nullptr),
             error) &&
         group.Commit(error);
}

}  // namespace fls3d
