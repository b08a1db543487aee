// Initialization of the elevation map by a discrete sweep (plane-sweep
// stereo in elevation): for K hypotheses φ_k evenly spaced over the aperture,
// the photometric L1 error of every target pixel against the warped sources,
// aggregated over a (2R+1)² window of mask pixels; each pixel takes the
// hypothesis of least aggregated cost, refined to sub-step precision by a
// parabola through its neighbours. The cost is non-convex in φ; the sweep
// gives the refinement a start within its basin.
//
// Brightness changes between views (beam pattern, receiver gain, heave)
// bias the L1 cost towards hypotheses that land on similarly bright pixels.
// SweepCost::kZncc instead scores each hypothesis by the zero-mean
// normalized cross-correlation of a (2r+1)² patch of target pixels against
// their warped source samples, which is invariant to an affine brightness
// change I' = a I + b (a > 0) of a source within the patch. L1 stays the
// default: with the photometric model on, the refinement ends in the same
// basin from either start on most of our simulated sets, and ZNCC was
// slightly worse on clean ones (docs/photometric_model.md has the figures).
#ifndef FLS3D_SOLVER_ELEVATION_SWEEP_H_
#define FLS3D_SOLVER_ELEVATION_SWEEP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "solver/elevation_problem.h"

namespace fls3d {

// The per-pixel cost of a hypothesis, before the window aggregation.
enum class SweepCost {
  kL1,    // |I_t - Ĩ_s|: needs brightness constancy
  kZncc,  // (1 - ZNCC) / 2 over a (2 zncc_radius + 1)² patch
};
const char* ToString(SweepCost cost);
// Else false with "sweep_cost = 'NAME' must be 'l1' or 'zncc'".
bool SweepCostFromString(const std::string& name, SweepCost* cost,
                         std::string* error);

struct ElevationSweepOptions {
  int num_hypotheses = 57;  // K >= 2, spanning [-aperture/2, +aperture/2]
  int window_radius = 2;    // R >= 0 [pixels], the cost aggregation window
  int num_threads = 2;      // >= 1
  // ZNCC by default (docs/photometric_model.md, "Brightness-invariant
  // initialization"): with the beam term and the speckle smoothing, the L1
  // sweep's start left t_z frames with a vertical beam pattern in a basin
  // offset by up to 0.05 rad that the refinement does not leave.
  SweepCost cost = SweepCost::kZncc;
  // kZncc: the patch radius r >= 1 [pixels], and the least share of the
  // patch that a source must see (mask pixels warped inside its fan) for
  // its correlation to count, in (0, 1].
  int zncc_radius = 2;
  double zncc_min_share = 0.5;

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
