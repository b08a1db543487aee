// Reads one triplet of a sequence folder into the solver's problem data:
// the target image and mask, the two source images, and their motions
// source_from_target = inverse(world_from_sonar[s]) * world_from_sonar[t]
// (FORMAT.md).
#ifndef FLS3D_IO_TRIPLET_PROBLEM_H_
#define FLS3D_IO_TRIPLET_PROBLEM_H_

#include <string>

#include "io/sequence.h"
#include "solver/elevation_problem.h"

namespace fls3d {

struct TripletData {
  ElevationProblemData problem;  // problem.sonar points at the caller's model
  Image truth_elevation_rad;     // elevation/NAME.npy, empty when absent
  bool has_truth = false;
};

// `sonar` must be built from sequence.sonar and outlive `data`. Errors name
// the file (missing or malformed image, mask or elevation) or the frame.
bool LoadTripletData(const Sequence& sequence, const Triplet& triplet,
                     const SonarModel& sonar, TripletData* data,
                     std::string* error);

}  // namespace fls3d

#endif  // FLS3D_IO_TRIPLET_PROBLEM_H_
