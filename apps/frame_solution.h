// The elevation map a command diagnoses for one triplet: read from an
// earlier `fls3d solve` output folder (NAME.elevation.npy, with the options
// its report.json records), or solved now. Shared by `fls3d diagnose` and
// `fls3d filter`.
#ifndef FLS3D_APPS_FRAME_SOLUTION_H_
#define FLS3D_APPS_FRAME_SOLUTION_H_

#include <string>

#include "io/triplet_problem.h"
#include "solver/elevation_solver.h"

namespace fls3d {

// The elevation map to diagnose and the options of the cost it was solved
// with, which the diagnosis must linearize. `solution_folder` empty: `data`
// solved now with `options` (*solved_with = options). Otherwise
// SOLUTION/NAME.elevation.npy (its size must be the sonar's), and
// *solved_with = `options` with the solver options SOLUTION/NAME.report.json
// records (io/solve_outputs.h; threads kept), or `options` unchanged when
// it records none (a report of fls3d infer, or of a solve before the key).
// A report of a solve that refined the motions is refused: that elevation
// belongs to motions --solution does not read (--refine_motion solves them).
// `fit`: the photometric self-check of the map under *solved_with (the
// solve's own when solved now: computing it again cost 3% of a diagnose).
bool FrameSolution(const ElevationSolverOptions& options,
                   const std::string& solution_folder, const std::string& name,
                   const TripletData& data, Image* elevation_rad,
                   ElevationSolverOptions* solved_with, PhotometricFit* fit,
                   std::string* error);

}  // namespace fls3d

#endif  // FLS3D_APPS_FRAME_SOLUTION_H_
