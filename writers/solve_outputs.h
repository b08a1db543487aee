// The outputs of `fls3d solve` for one target frame NAME (FORMAT.md names):
//   NAME.elevation.npy  <f4 (H, W) radians, NaN outside the solved pixels
//   NAME.report.json    the SolveSummary (termination, costs, timings, ...)
//                       and the options solved with ("options",
//                       docs/format_extensions.md)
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

// The report as JSON text; `truth` may be null, `options` (those solved
// with, written as "options") too.
std::string SolveReportJson(const std::string& name,
                            const SolveSummary& summary,
                            const ElevationSolution& solution,
                            const ElevationErrorStats* truth,
                            const ElevationSolverOptions* options = nullptr);

// The options a solve ran with, as report.json's "options" holds them (the
// cost's weights and scales, the stages, the refinement and the motion
// prior; not the threads, which do not change the result), as JSON text.
std::string SolverOptionsJson(const ElevationSolverOptions& options);

// Reads the "options" of the report at `path` over `*options` (threads and
// context are kept). *found = false, options untouched, when the file or its
// "options" key is absent (a report of another writer, or of a solve before
// the key existed). False with "PATH: key 'options.NAME': ..." on a value of
// the wrong type or options that fail Check().
bool ReadSolveReportOptions(const std::string& path,
                            ElevationSolverOptions* options, bool* found,
                            std::string* error);

// A binary little-endian PLY of the solved pixels.
std::string SolvedPointCloudPly(const SonarModel& sonar, const Image& target,
                                const ElevationSolution& solution);

// Writes the four files into `folder`, each atomically, and with refined
// motions NAME.motion.png (motion_picture.h; `true_motion_correction`, one
// per source, or null). `truth` may be null.
bool WriteSolveOutputs(
    const std::string& folder, const std::string& name, const SonarModel& sonar,
    const Image& target, const ElevationSolution& solution,
    const SolveSummary& summary, const Image* truth,
    const ElevationSolverOptions& options, std::string* error,
    const std::vector<MotionVector>* true_motion_correction = nullptr);

}  // namespace fls3d

#endif  // FLS3D_WRITERS_SOLVE_OUTPUTS_H_
