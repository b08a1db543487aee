// The dense ground truth of the point-cloud metrics (eval/surface_polylines.h):
// for each beam, the first surfaces that rays in the beam's centre-azimuth
// plane meet across the elevation aperture, inside the range window, as
// polylines in the sonar frame [m]. First hits only, so shadowed ground is
// absent, as it is from the image.
//
// Rays are spread uniformly over the aperture, edges included; neighbouring
// rays are joined by an edge when they hit the same surface with a range
// step no larger than that of a surface seen at min_graze_deg (the
// renderer's rule for joining rays into segments), so an occlusion edge
// breaks the polyline instead of bridging the shadow.
#ifndef FLS3D_DATASETS_SENSED_SURFACE_H_
#define FLS3D_DATASETS_SENSED_SURFACE_H_

#include <string>

#include "datasets/scene.h"
#include "eval/surface_polylines.h"
#include "solver/rigid_motion.h"
#include "solver/sonar_model.h"

namespace fls3d {

struct SensedSurfaceOptions {
  int elevation_rays = 512;    // rays per beam across the aperture, >= 2
  double min_graze_deg = 2.0;  // steeper range steps break a polyline [deg]
  int num_threads = 0;         // 0 = all cores; output does not depend on it

  bool Check(std::string* error) const;
};

// Requires options.Check() (CHECK).
SurfacePolylines TraceSensedSurface(const Scene& scene, const SonarModel& sonar,
                                    const Rigid3d& world_from_sonar,
                                    const SensedSurfaceOptions& options);

}  // namespace fls3d

#endif  // FLS3D_DATASETS_SENSED_SURFACE_H_
