// Initialization of the elevation map by a discrete sweep (plane-sweep
// stereo in elevation): for K hypotheses φ_k evenly spaced over the aperture,
// the photometric L1 error of every target pixel against the warped sources,
// aggregated over a (2R+1)² window of mask pixels; each pixel takes the
// hypothesis of least aggregated cost, refined to sub-step precision by a
// parabola through its neighbours. The cost is non-convex in φ; the sweep
// gives the refinement a start within its basin.
#ifndef FLS3D_SOLVER_ELEVATION_SWEEP_H_
#define FLS3D_SOLVER_ELEVATION_SWEEP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "solver/elevation_problem.h"

namespace fls3d {

struct ElevationSweepOptions {
  int num_hypotheses = 57;  // K >= 2, spanning [-aperture/2, +aperture/2]
  int window_radius = 2;    // R >= 0 [pixels]
  int num_threads = 2;      // >= 1

  bool Check(std::string* error) const;
};

struct ElevationSweepResult {
  Image elevation_rad;  // NaN where no source sees the pixel
  Mask seen;            // 1 where some hypothesis is seen by a source
  // Per pixel, how many hypotheses leave the pixel inside some source fan.
  std::vector<int> num_valid_hypotheses;
};

// Only which mask pixels some source sees at some of the K hypotheses (the
// sweep's `seen`, without its costs): for initializations from elsewhere.
void FindSeenPixels(const ElevationSweepOptions& options,
                    const ElevationProblemData& data, Mask* seen);

// Requires options.Check() and data.Check().
void SweepElevation(const ElevationSweepOptions& options,
                    const ElevationProblemData& data,
                    ElevationSweepResult* result);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_ELEVATION_SWEEP_H_
