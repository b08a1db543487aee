// frames.csv (FORMAT.md): header `name,tx,ty,tz,qx,qy,qz,qw`, one
// world_from_sonar pose per frame in time order; extra columns are ignored.
#ifndef FLS3D_IO_FRAMES_CSV_H_
#define FLS3D_IO_FRAMES_CSV_H_

#include <string>
#include <vector>

#include "solver/rigid_motion.h"

namespace fls3d {

struct FramePose {
  std::string name;          // image file stem: images/<name>.png
  Rigid3d world_from_sonar;  // maps sonar-frame points into the world frame
  // Optional navigation σ of this pose (docs/format_extensions.md, columns
  // rot_sigma_deg and trans_sigma_m): the per-axis σ of its error about and
  // along its own sonar axes [rad] and [m]; 0 = not given. refine_motion's
  // prior on source_from_target combines the source's and the target's
  // (triplet_problem.h).
  double rot_sigma_rad = 0.0;
  double trans_sigma_m = 0.0;
};

// The optional σ columns' bounds: a σ must be > 0 and at most these (a
// larger one is no navigation, and a typo of units more likely).
constexpr double kMaxRotSigmaDeg = 30.0;
constexpr double kMaxTransSigmaM = 10.0;

// A frame name is a file stem (images/<name>.png): non-empty, without '/',
// backslash, ',', control characters or surrounding spaces, not "." or "..".
// False with a message quoting the name otherwise.
bool CheckFrameName(const std::string& name, std::string* error);

// Errors name the file, the line number and the column: missing header
// columns, wrong field count, non-numeric or non-finite values, a quaternion
// whose norm differs from 1 by more than 1e-3 (it is then normalized exactly),
// empty or duplicate frame names, no frames at all; with the optional
// columns rot_sigma_deg and trans_sigma_m (both or neither), a σ that is not
// in (0, kMaxRotSigmaDeg] or (0, kMaxTransSigmaM].
bool ReadFramesCsv(const std::string& path, std::vector<FramePose>* frames,
                   std::string* error);
// Writes with full double precision (round trips bit-exactly), atomically;
// the σ columns when any frame has a σ (then every frame must have both).
bool WriteFramesCsv(const std::string& path,
                    const std::vector<FramePose>& frames, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_IO_FRAMES_CSV_H_
