// Test-only: an analytic textured seabed plane seen by a sonar, rendered in
// closed form (no simulator), so that solver tests have exact ground truth
// and brightness constancy by construction.
#ifndef FLS3D_TEST_SUPPORT_TEST_SCENE_H_
#define FLS3D_TEST_SUPPORT_TEST_SCENE_H_

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "solver/elevation_problem.h"
#include "solver/motion_field.h"
#include "solver/rigid_motion.h"
#include "solver/sonar_model.h"
#include "solver/unknown_index.h"

namespace fls3d {
namespace test_util {

// Plane n·p = height in the target sonar frame; n = (sin τ, 0, cos τ) is the
// downward normal of a sonar at `height_m` pitched down by τ = `tilt_rad`
// (z = x × y points down, so the seabed has positive elevation near and
// negative far).
struct PlaneScene {
  double height_m = 0.9;
  double tilt_rad = 20.7 * kPi / 180.0;

  Eigen::Vector3d Normal() const {
    return Eigen::Vector3d(std::sin(tilt_rad), 0.0, std::cos(tilt_rad));
  }
  // Albedo of a point on the plane (target frame): oriented sinusoids with
  // wavelengths of 17-60 cm, resolved by the test sonars' pixels (point
  // sampling does not alias them).
  static double Albedo(const Eigen::Vector3d& p) {
    return 0.5 + 0.16 * std::sin(31.0 * p.x() + 9.0 * p.y()) +
           0.14 * std::sin(29.0 * p.y() - 11.0 * p.x() + 1.0) +
           0.10 * std::sin(10.0 * p.x() + 35.0 * p.y() + 2.0) +
           0.06 * std::sin(37.0 * p.x() - 19.0 * p.y());
  }

  // Renders the view of a sonar with `source_from_target` (identity = the
  // target): intensity = albedo at the ray's hit, 0 where the elevation arc
  // misses the plane within the aperture; `elevation` gets the hit's φ.
  void Render(const SonarModel& sonar, const Rigid3d& source_from_target,
              Image* image, Image* elevation) const {
    const Eigen::Matrix3d r = source_from_target.rotation.toRotationMatrix();
    const Eigen::Vector3d n = r * Normal();
    const double h = height_m + n.dot(source_from_target.translation);
    const Rigid3d target_from_source = source_from_target.Inverse();
    *image = Image(sonar.rows(), sonar.cols(), 0.0f);
    *elevation = Image(sonar.rows(), sonar.cols(),
                       std::numeric_limits<float>::quiet_NaN());
    for (int i = 0; i < sonar.rows(); ++i) {
      for (int j = 0; j < sonar.cols(); ++j) {
        const double range = sonar.RangeOfRow(static_cast<double>(i));
        const double theta = sonar.AzimuthOfCol(static_cast<double>(j));
        // n·p = range (A cosφ + B sinφ) = h.
        const double a = n.x() * std::cos(theta) + n.y() * std::sin(theta);
        const double b = n.z();
        const double norm = std::hypot(a, b);
        const double c = h / (range * norm);
        if (std::abs(c) > 1.0) continue;
        const double alpha = std::atan2(b, a);
        for (double phi : {alpha - std::acos(c), alpha + std::acos(c)}) {
          if (std::abs(phi) > sonar.max_elevation_rad()) continue;
          const Eigen::Vector3d p = PointFromPolar(range, theta, phi);
          (*image)(i, j) = static_cast<float>(Albedo(target_from_source * p));
          (*elevation)(i, j) = static_cast<float>(phi);
          break;
        }
      }
    }
  }
};

// A target and two sources moved by ±`twist` (different magnitudes so that
// the two sources differ), rendered from the plane.
inline void MakePlaneTriplet(const SonarModel& sonar, const Twist& twist,
                             ElevationProblemData* data, Image* truth) {
  const PlaneScene scene;
  data->sonar = &sonar;
  Image unused;
  scene.Render(sonar, Rigid3d(), &data->target, truth);
  data->mask = Mask(data->target.rows(), data->target.cols());
  for (size_t p = 0; p < data->target.size(); ++p) {
    data->mask[p] = std::isfinite(truth->data()[p]) ? 1 : 0;
  }
  data->sources.clear();
  for (double k : {-1.0, 0.8}) {
    Twist t = twist;
    t.translation_m *= k;
    t.rotation_rad *= k;
    ElevationSource source;
    source.source_from_target = SourceFromTargetOfTwist(t);
    scene.Render(sonar, source.source_from_target, &source.image, &unused);
    data->sources.push_back(source);
  }
}

// The unknowns of a diagnosis at the truth: `index` over the mask pixels
// with a finite truth, `phi` their truth.
inline void UnknownsAtTruth(const ElevationProblemData& data,
                            const Image& truth, UnknownIndex* index,
                            std::vector<double>* phi) {
  *index = UnknownIndex(truth.rows(), truth.cols());
  phi->clear();
  for (size_t p = 0; p < truth.size(); ++p) {
    if (!data.mask[p] || !std::isfinite(truth.data()[p])) continue;
    index->Add(p);
    phi->push_back(truth.data()[p]);
  }
}

// Adds independent N(0, sigma²) noise to the target and source images
// (not clamped), the same for a given seed.
inline void AddGaussianNoise(double sigma, unsigned seed,
                             ElevationProblemData* data) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  auto add = [&](Image* image) {
    for (size_t p = 0; p < image->size(); ++p) {
      image->data()[p] += static_cast<float>(normal(random));
    }
  };
  add(&data->target);
  for (ElevationSource& source : data->sources) add(&source.image);
}

// The default geometry with `num_range_bins` x `num_beams` pixels.
inline SonarGeometry SonarOfSize(int num_range_bins, int num_beams) {
  SonarGeometry g;
  g.num_range_bins = num_range_bins;
  g.num_beams = num_beams;
  return g;
}

// A 128x32 sonar of the default geometry, for fast solver tests.
inline SonarGeometry SmallSonar() { return SonarOfSize(128, 32); }

// A pure roll (ω_x) of `deg` degrees.
inline Twist Roll(double deg) {
  Twist t;
  t.rotation_rad.x() = DegToRad(deg);
  return t;
}

// Mean absolute error over pixels with truth and an estimate.
inline double Mae(const Image& estimate, const Image& truth, int* count) {
  double sum = 0.0;
  *count = 0;
  for (size_t p = 0; p < truth.size(); ++p) {
    const double e = estimate.data()[p], t = truth.data()[p];
    if (!std::isfinite(e) || !std::isfinite(t)) continue;
    sum += std::abs(e - t);
    ++*count;
  }
  return *count > 0 ? sum / *count : std::nan("");
}

}  // namespace test_util
}  // namespace fls3d

#endif  // FLS3D_TEST_SUPPORT_TEST_SCENE_H_
