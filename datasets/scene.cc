#include "datasets/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fls3d {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Ray/axis-aligned box (slab method) in the box's local frame; the box spans
// [lo, hi]. Returns the entry distance (> 0) and the entry face normal.
bool IntersectSlabs(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                    const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                    double* t, Eigen::Vector3d* normal) {
  double t_near = -kInf, t_far = kInf;
  int axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-15) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double t0 = (lo[a] - o[a]) / d[a];
    double t1 = (hi[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) {
      t_near = t0;
      axis = a;
    }
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return false;
  }
  if (axis < 0 || t_near <= 0.0) return false;  // no entry in front of us
  *t = t_near;
  *normal = Eigen::Vector3d::Zero();
  (*normal)[axis] = d[axis] > 0.0 ? -1.0 : 1.0;
  return true;
}

bool IntersectCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                       double radius, double z_top, double z_bottom, double* t,
                       Eigen::Vector3d* normal) {
  double best = kInf;
  // Side: (ox + t dx)^2 + (oy + t dy)^2 = R^2.
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 1e-15) {
    const double b = 2.0 * (o.x() * d.x() + o.y() * d.y());
    const double c = o.x() * o.x() + o.y() * o.y() - radius * radius;
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) {
      const double s = (-b - std::sqrt(disc)) / (2.0 * a);
      const double z = o.z() + s * d.z();
      if (s > 0.0 && z >= z_top && z <= z_bottom) {
        best = s;
        *normal = Eigen::Vector3d(o.x() + s * d.x(), o.y() + s * d.y(), 0.0)
                      .normalized();
      }
    }
  }
  // Caps (z down: the top cap has the smaller z and faces -z).
  for (const double zc : {z_top, z_bottom}) {
    if (std::abs(d.z()) < 1e-15) continue;
    const double s = (zc - o.z()) / d.z();
    if (s <= 0.0 || s >= best) continue;
    const double x = o.x() + s * d.x(), y = o.y() + s * d.y();
    if (x * x + y * y > radius * radius) continue;
    best = s;
    *normal = Eigen::Vector3d(0.0, 0.0, zc == z_top ? -1.0 : 1.0);
  }
  if (best == kInf) return false;
  *t = best;
  return true;
}

bool IntersectEllipsoid(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                        const Eigen::Vector3d& semi, double* t,
                        Eigen::Vector3d* normal) {
  const Eigen::Vector3d os = o.cwiseQuotient(semi);
  const Eigen::Vector3d ds = d.cwiseQuotient(semi);
  const double a = ds.squaredNorm();
  const double b = 2.0 * os.dot(ds);
  const double c = os.squaredNorm() - 1.0;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return false;
  const double s = (-b - std::sqrt(disc)) / (2.0 * a);
  if (s <= 0.0) return false;
  *t = s;
  const Eigen::Vector3d p = o + s * d;
  *normal = p.cwiseQuotient(semi.cwiseProduct(semi)).normalized();
  return true;
}

}  // namespace

void Scene::AddObjectOnSeabed(SceneObject::Kind kind, double x, double y,
                              const Eigen::Vector3d& size, double yaw_rad,
                              double reflectivity) {
  SceneObject object;
  object.kind = kind;
  object.position = Eigen::Vector3d(x, y, -terrain_.Height(x, y));
  object.size = size;
  object.yaw_rad = yaw_rad;
  object.reflectivity = reflectivity;
  objects_.push_back(object);
  double radius = 0.0;
  switch (kind) {
    case SceneObject::Kind::kBox:
      radius = 0.5 * size.norm() + 0.5 * size.z();
      break;
    case SceneObject::Kind::kCylinder:
      radius = size.x() + size.z();
      break;
    case SceneObject::Kind::kRock:
      radius = size.maxCoeff();
      break;
  }
  bound_radius_.push_back(radius);
}

bool Scene::IntersectTerrain(const Eigen::Vector3d& origin,
                             const Eigen::Vector3d& dir, double max_range_m,
                             double* t_hit) const {
  // Conservative sphere-tracing on the vertical gap g(t) = -h(x, y) - z (> 0
  // above the seabed): g falls at most at rate dz + slope |d_xy| per metre,
  // so a step of g / rate cannot cross the surface.
  const double horizontal = std::sqrt(dir.x() * dir.x() + dir.y() * dir.y());
  const double rate = dir.z() + terrain_.max_slope() * horizontal;
  auto gap = [&](double t) {
    const Eigen::Vector3d p = origin + t * dir;
    return -terrain_.Height(p.x(), p.y()) - p.z();
  };
  double t = 0.0;
  double g = gap(t);
  if (g <= 0.0) return false;  // the sensor is inside the ground
  if (rate <= 0.0) return false;
  // Heights never exceed max_height: skip straight to that plane.
  const double z_top = -terrain_.max_height_m();
  if (origin.z() < z_top) {
    if (dir.z() <= 0.0) return false;
    t = (z_top - origin.z()) / dir.z();
    if (t > max_range_m) return false;
    g = gap(t);
  }
  const double min_step = 0.125 * terrain_.cell_m();
  double t_prev = t;
  while (g > 0.0) {
    if (t >= max_range_m) return false;
    t_prev = t;
    t = std::min(t + std::max(g / rate, min_step), max_range_m);
    g = gap(t);
  }
  // Bracketed crossing in (t_prev, t]: bisection then a final secant step.
  double lo = t_prev, hi = t, g_lo = gap(lo), g_hi = g;
  for (int i = 0; i < 20 && hi - lo > 1e-6; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double gm = gap(mid);
    if (gm > 0.0) {
      lo = mid;
      g_lo = gm;
    } else {
      hi = mid;
      g_hi = gm;
    }
  }
  *t_hit = g_lo - g_hi > 0.0 ? lo + (hi - lo) * g_lo / (g_lo - g_hi) : hi;
  return true;
}

bool Scene::Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                      double max_range_m, RayHit* hit) const {
  double best = max_range_m;
  int best_id = -1;
  Eigen::Vector3d best_normal;
  for (size_t k = 0; k < objects_.size(); ++k) {
    const SceneObject& object = objects_[k];
    const Eigen::Vector3d rel = origin - object.position;
    // Bounding sphere (around a centre raised by half the height) cull.
    const Eigen::Vector3d centre_rel =
        rel + Eigen::Vector3d(0.0, 0.0, 0.5 * object.size.z());
    const double along = -centre_rel.dot(dir);
    const double miss2 = centre_rel.squaredNorm() - along * along;
    if (miss2 > bound_radius_[k] * bound_radius_[k]) continue;
    if (along + bound_radius_[k] < 0.0) continue;
    double t = kInf;
    Eigen::Vector3d normal;
    bool found = false;
    const double c = std::cos(object.yaw_rad), s = std::sin(object.yaw_rad);
    // World -> object-local: rotate by -yaw about z.
    const Eigen::Vector3d o(c * rel.x() + s * rel.y(),
                            -s * rel.x() + c * rel.y(), rel.z());
    const Eigen::Vector3d d(c * dir.x() + s * dir.y(),
                            -s * dir.x() + c * dir.y(), dir.z());
    switch (object.kind) {
      case SceneObject::Kind::kBox: {
        const Eigen::Vector3d half(0.5 * object.size.x(), 0.5 * object.size.y(),
                                   0.0);
        // z down: the box spans z in [-height, 0] above its bottom centre,
        // and extends a little below it so that it sits flush on slopes.
        found = IntersectSlabs(
            o, d, Eigen::Vector3d(-half.x(), -half.y(), -object.size.z()),
            Eigen::Vector3d(half.x(), half.y(), 0.5 * object.size.z()), &t,
            &normal);
        break;
      }
      case SceneObject::Kind::kCylinder:
        found = IntersectCylinder(o, d, object.size.x(), -object.size.z(),
                                  0.5 * object.size.z(), &t, &normal);
        break;
      case SceneObject::Kind::kRock:
        found = IntersectEllipsoid(o, d, object.size, &t, &normal);
        break;
    }
    if (!found || t >= best) continue;
    best = t;
    best_id = static_cast<int>(k) + 1;
    // Object-local -> world: rotate by +yaw.
    best_normal = Eigen::Vector3d(c * normal.x() - s * normal.y(),
                                  s * normal.x() + c * normal.y(), normal.z());
  }
  double t_terrain = 0.0;
  if (IntersectTerrain(origin, dir, best, &t_terrain) && t_terrain < best) {
    const Eigen::Vector3d p = origin + t_terrain * dir;
    hit->range_m = t_terrain;
    hit->normal = terrain_.Normal(p.x(), p.y());
    hit->reflectivity = albedo_.Reflectivity(p.x(), p.y());
    hit->surface_id = 0;
    return true;
  }
  if (best_id < 0) return false;
  hit->range_m = best;
  hit->normal = best_normal;
  hit->reflectivity = objects_[best_id - 1].reflectivity;
  hit->surface_id = best_id;
  return true;
}

}  // namespace fls3d
