#include "apps/frame_solution.h"

#include "io/atomic_file.h"
#include "io/elevation_map.h"
#include "writers/solve_outputs.h"

namespace fls3d {

bool FrameSolution(const ElevationSolverOptions& options,
                   const std::string& solution_folder, const std::string& name,
                   const TripletData& data, Image* elevation_rad,
                   ElevationSolverOptions* solved_with, PhotometricFit* fit,
                   std::string* error) {
  *solved_with = options;
  if (!solution_folder.empty()) {
    const std::string report = JoinPath(solution_folder, name + ".report.json");
    bool found = false;
    if (!ReadElevationMap(JoinPath(solution_folder, name + ".elevation.npy"),
                          data.problem.sonar->geometry(), elevation_rad,
                          error) ||
        !ReadSolveReportOptions(report, solved_with, &found, error)) {
      return false;
    }
    if (solved_with->refine_motion) {
      *error = report +
               ": key 'options.refine_motion' is true: this elevation belongs "
               "to refined motions, which --solution does not read (diagnose "
               "with --refine_motion instead)";
      return false;
    }
    *fit = AssessSolutionFit(*solved_with, data.problem, *elevation_rad);
    return true;
  }
  ElevationSolution solution;
  SolveSummary summary;
  if (!SolveElevation(options, data.problem, &solution, &summary, error)) {
    return false;
  }
  *elevation_rad = solution.elevation_rad;
  *fit = summary.fit;
  return true;
}

}  // namespace fls3d
