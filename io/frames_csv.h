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
};

// A frame name is a file stem (images/<name>.png): non-empty, without '/',
// backslash, ',', control characters or surrounding spaces, not "." or "..".
// False with a message quoting the name otherwise.
bool CheckFrameName(const std::string& name, std::string* error);

// Errors name the file, the line number and the column: missing header
// columns, wrong field count, non-numeric or non-finite values, a quaternion
// whose norm differs from 1 by more than 1e-3 (it is then normalized exactly),
// empty or duplicate frame names, no frames at all.
bool ReadFramesCsv(const std::string& path, std::vector<FramePose>* frames,
                   std::string* error);
// Writes with full double precision (round trips bit-exactly), atomically.
bool WriteFramesCsv(const std::string& path,
                    const std::vector<FramePose>& frames, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_IO_FRAMES_CSV_H_
