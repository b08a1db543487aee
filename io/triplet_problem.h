// Reads one triplet of a sequence folder into the solver's problem data:
// the target image and mask, the two source images, and their motions
// source_from_target = inverse(world_from_sonar[s]) * world_from_sonar[t]
// (FORMAT.md).
#ifndef FLS3D_IO_TRIPLET_PROBLEM_H_
#define FLS3D_IO_TRIPLET_PROBLEM_H_

#include <string>

#include "io/sequence.h"
#include "solver/elevation_problem.h"
#include "solver/motion_block.h"

namespace fls3d {

struct TripletData {
  ElevationProblemData problem;  // problem.sonar points at the caller's model
  Image truth_elevation_rad;     // elevation/NAME.npy, empty when absent
  bool has_truth = false;
  // With the sequence's frames_true.csv (naming the triplet's frames): per
  // source ξ(true, given) (motion_block.h's MotionDifference), else empty.
  std::vector<MotionVector> true_motion_correction;
};

// refine_motion's prior σ of source_from_target (ElevationSource::
// motion_prior_sigma) from the frames' optional navigation σ (frames_csv.h):
// per axis sqrt(σ_source² + σ_target²), the two poses' errors independent
// (the target's, isotropic, keeps its σ when rotated into the source frame;
// the source's rotation error moves t by ω × t, neglected: |t| σ_ω is well
// below σ_t between pings). Zeros (= the solver's options) when either frame
// has none.
Eigen::Matrix<double, 6, 1> MotionPriorSigma(const FramePose& source,
                                             const FramePose& target);

// `sonar` must be built from sequence.sonar and outlive `data`. Errors name
// the file (missing or malformed image, mask or elevation) or the frame.
bool LoadTripletData(const Sequence& sequence, const Triplet& triplet,
                     const SonarModel& sonar, TripletData* data,
                     std::string* error);

}  // namespace fls3d

#endif  // FLS3D_IO_TRIPLET_PROBLEM_H_
