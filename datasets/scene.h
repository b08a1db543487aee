// What the simulated sonar sees: the terrain heightfield, its albedo, and
// optional objects resting on it (boxes, vertical cylinders, half-buried
// ellipsoidal rocks) that cast shadows and occlude. World frame: z down,
// seabed surface z = -height (terrain.h).
#ifndef FLS3D_DATASETS_SCENE_H_
#define FLS3D_DATASETS_SCENE_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "datasets/albedo.h"
#include "datasets/terrain.h"

namespace fls3d {

struct SceneObject {
  enum class Kind { kBox, kCylinder, kRock };
  Kind kind = Kind::kBox;
  // Box: centre of the bottom face; cylinder: centre of the bottom disc; rock:
  // centre of the ellipsoid. World frame [m].
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  // Box: full sizes along its local x, y and height; cylinder: (radius,
  // radius, height); rock: semi-axes [m].
  Eigen::Vector3d size = Eigen::Vector3d(0.3, 0.3, 0.2);
  double yaw_rad = 0.0;       // rotation about world z [rad]
  double reflectivity = 0.8;  // μ, unitless 0..1
};

struct RayHit {
  double range_m = 0.0;       // distance along the unit ray [m]
  Eigen::Vector3d normal;     // unit, water side (faces the ray)
  double reflectivity = 0.0;  // μ at the hit
  int surface_id = -1;        // 0 = terrain, 1 + index = objects
};

class Scene {
 public:
  Scene(Heightfield terrain, AlbedoTexture albedo)
      : terrain_(std::move(terrain)), albedo_(albedo) {}

  const Heightfield& terrain() const { return terrain_; }
  const std::vector<SceneObject>& objects() const { return objects_; }
  // Adds an object; a box or cylinder at world (x, y) rests on the terrain
  // height there, a rock's centre sits at that height (half buried).
  void AddObjectOnSeabed(SceneObject::Kind kind, double x, double y,
                         const Eigen::Vector3d& size, double yaw_rad,
                         double reflectivity);

  // The first surface the ray origin + t dir (dir unit) meets for t in
  // [0, max_range_m], or false.
  bool Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                 double max_range_m, RayHit* hit) const;

 private:
  bool IntersectTerrain(const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& dir, double max_range_m,
                        double* t) const;

  Heightfield terrain_;
  AlbedoTexture albedo_;
  std::vector<SceneObject> objects_;
  std::vector<double> bound_radius_;  // bounding sphere per object
};

}  // namespace fls3d

#endif  // FLS3D_DATASETS_SCENE_H_
