// TUM-format trajectories (`timestamp tx ty tz qx qy qz qw` per line,
// whitespace-separated, '#' comments), used to give imported recordings real
// poses. Each pose is taken as world_from_sonar (FORMAT.md): it must describe
// the sonar's own frame, not a vehicle's.
#ifndef FLS3D_ARIS_TUM_POSES_H_
#define FLS3D_ARIS_TUM_POSES_H_

#include <string>
#include <vector>

#include "solver/rigid_motion.h"

namespace fls3d {

struct TimedPose {
  double time_s = 0.0;  // timestamp [s] (the recording's clock)
  Rigid3d world_from_sonar;
};

// Errors name the file, the line and the field: wrong field count,
// non-numeric or non-finite values, a quaternion whose norm differs from 1 by
// more than 1e-3 (it is normalized exactly otherwise), timestamps not
// strictly increasing, no poses.
bool ReadTumPoses(const std::string& path, std::vector<TimedPose>* poses,
                  std::string* error);

// Index of the pose nearest in time to `time_s`, or -1 when the nearest is
// farther than `tolerance_s`. `poses` must be sorted by time.
int NearestPose(const std::vector<TimedPose>& poses, double time_s,
                double tolerance_s);

}  // namespace fls3d

#endif  // FLS3D_ARIS_TUM_POSES_H_
