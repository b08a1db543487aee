#include "apps/frame_solution.h"

#include <algorithm>
#include <thread>

#include "io/atomic_file.h"
#include "io/elevation_map.h"

namespace fls3d {

int ThreadsFromFlag(int threads) {
  return threads > 0
             ? threads
             : std::max(1,
                        static_cast<int>(std::thread::hardware_concurrency()));
}

bool FrameSolution(const ElevationSolverOptions& options,
                   const std::string& solution_folder, const std::string& name,
                   const TripletData& data, Image* elevation_rad,
                   std::string* error) {
  if (!solution_folder.empty()) {
    return ReadElevationMap(JoinPath(solution_folder, name + ".elevation.npy"),
                            data.problem.sonar->geometry(), elevation_rad,
                            error);
  }
  ElevationSolution solution;
  SolveSummary summary;
  if (!SolveElevation(options, data.problem, &solution, &summary, error)) {
    return false;
  }
  *elevation_rad = solution.elevation_rad;
  return true;
}

PhotometricFit FrameFit(const ElevationSolverOptions& options,
                        const ElevationProblemData& data,
                        const Image& elevation_rad) {
  return AssessPhotometricFit(
      options.fit, options.photometric_model ? &options.gain_field : nullptr,
      data, elevation_rad);
}

}  // namespace fls3d
