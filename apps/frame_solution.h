// The elevation map a command diagnoses for one triplet: read from an
// earlier `fls3d solve` output folder (NAME.elevation.npy), or solved now
// with the solver's defaults. Shared by `fls3d diagnose` and `fls3d filter`.
#ifndef FLS3D_APPS_FRAME_SOLUTION_H_
#define FLS3D_APPS_FRAME_SOLUTION_H_

#include <string>

#include "io/triplet_problem.h"
#include "solver/elevation_solver.h"

namespace fls3d {

// Number of threads for --threads (0 = every core).
int ThreadsFromFlag(int threads);

// `solution_folder` empty: solve `data` with `options`; otherwise read
// SOLUTION/NAME.elevation.npy (its size must be the sonar's).
bool FrameSolution(const ElevationSolverOptions& options,
                   const std::string& solution_folder, const std::string& name,
                   const TripletData& data, Image* elevation_rad,
                   std::string* error);

// The photometric fit of `elevation_rad` under the solver's model
// (solver/photometric_fit.h), for the verdict (VerdictWithFit).
PhotometricFit FrameFit(const ElevationSolverOptions& options,
                        const ElevationProblemData& data,
                        const Image& elevation_rad);

}  // namespace fls3d

#endif  // FLS3D_APPS_FRAME_SOLUTION_H_
