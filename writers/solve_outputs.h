// The outputs of `fls3d solve` for one target frame NAME (FORMAT.md names):
//   NAME.elevation.npy  <f4 (H, W) radians, NaN outside the solved pixels
//   NAME.report.json    the SolveSummary (termination, costs, timings, ...)
//   NAME.ply            the solved pixels as 3D points in the sonar frame
//                       (Eq. 3), with the target intensity as grey colour
//   NAME.solve.png      target, elevation and (with ground truth) error, in
//                       polar and fan view, for people
#ifndef FLS3D_WRITERS_SOLVE_OUTPUTS_H_
#define FLS3D_WRITERS_SOLVE_OUTPUTS_H_

#include <string>

#include "eval/elevation_error.h"  // CompareElevation, the report's MAE
#include "solver/elevation_solver.h"

namespace fls3d {

// The report as JSON text; `truth` may be null.
std::string SolveReportJson(const std::string& name,
                            const SolveSummary& summary,
                            const ElevationSolution& solution,
                            const ElevationErrorStats* truth);

// A binary little-endian PLY of the solved pixels.
std::string SolvedPointCloudPly(const SonarModel& sonar, const Image& target,
                                const ElevationSolution& solution);

// Writes the four files into `folder`, each atomically. `truth` may be null.
bool WriteSolveOutputs(const std::string& folder, const std::string& name,
                       const SonarModel& sonar, const Image& target,
                       const ElevationSolution& solution,
                       const SolveSummary& summary, const Image* truth,
                       std::string* error);

}  // namespace fls3d

#endif  // FLS3D_WRITERS_SOLVE_OUTPUTS_H_
