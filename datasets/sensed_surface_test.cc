#include "datasets/sensed_surface.h"

#include <gtest/gtest.h>

#include <cmath>

#include "datasets/mount.h"
#include "datasets/scene.h"
#include "datasets/sonar_renderer.h"
#include "datasets/terrain.h"
#include "eval/frame_metrics.h"

namespace fls3d {
namespace {

SonarGeometry SmallSonar() {
  SonarGeometry g;  // ARIS ranges and apertures, 3 mm bins, fewer beams
  g.num_beams = 16;
  return g;
}

Eigen::Vector3d World(const Rigid3d& world_from_sonar,
                      const Eigen::Vector3f& point) {
  return world_from_sonar * Eigen::Vector3d(point.cast<double>());
}

Scene FlatScene() {
  TerrainOptions terrain;
  terrain.noise = "flat";
  terrain.extent_m = 8.0;
  terrain.cell_m = 0.02;
  AlbedoOptions albedo;
  albedo.patch_amplitude = 0.0;
  albedo.grain_amplitude = 0.0;
  return Scene(GenerateTerrain(terrain, 1), AlbedoTexture(albedo, 1));
}

// Over a flat seabed every vertex lies on it, inside the range window, in
// its beam's centre plane, and the polylines join all rays of a beam.
TEST(SensedSurfaceTest, FlatSeabedPolylinesLieOnTheSeabed) {
  const SonarModel sonar(SmallSonar());
  const Mount mount = FitMount(sonar.geometry(), 1.0);
  const Rigid3d pose = MountedPose(mount, 2.0, 4.0, 0.0, 0.0);
  SensedSurfaceOptions options;
  options.elevation_rays = 256;
  const SurfacePolylines s =
      TraceSensedSurface(FlatScene(), sonar, pose, options);
  ASSERT_GT(s.vertices.size(), 16u * 200);
  // One polyline per beam: vertices - edges = number of beams.
  EXPECT_EQ(s.vertices.size() - s.edges.size(), 16u);
  for (const Eigen::Vector3f& v : s.vertices) {
    const Eigen::Vector3d world = World(pose, v);
    ASSERT_NEAR(world.z(), 0.0, 1e-5);  // seabed z = -height = 0
    double range, azimuth, elevation;
    PolarFromPoint(Eigen::Vector3d(v.cast<double>()), &range, &azimuth,
                   &elevation);
    EXPECT_GE(range, sonar.geometry().range_min_m - 1e-6);
    EXPECT_LE(range, sonar.geometry().range_max_m + 1e-6);
    EXPECT_LE(std::abs(elevation), sonar.max_elevation_rad() + 1e-6);
  }
  // The same rays with 1 or 2 threads.
  options.num_threads = 1;
  const SurfacePolylines one =
      TraceSensedSurface(FlatScene(), sonar, pose, options);
  ASSERT_EQ(one.vertices.size(), s.vertices.size());
  EXPECT_EQ(one.vertices.back(), s.vertices.back());
}

// The renderer's own ground-truth map, scored against the sensed surface of
// the same pose: nearly every point within 1 mm of it; the surface between
// two points of a beam (3 mm / cos(graze) = 3.1-3.5 mm apart) is within
// 1 mm of one for 2 mm of those, so recall < 1 mm is 57-64%, < 3 mm all.
// A map 2 mrad off loses both f-scores.
TEST(SensedSurfaceTest, TheRenderedTruthLiesOnTheSensedSurface) {
  const SonarModel sonar(SmallSonar());
  const Mount mount = FitMount(sonar.geometry(), 1.0);
  const Rigid3d pose = MountedPose(mount, 2.0, 4.0, 0.0, 0.0);
  const Scene scene = FlatScene();
  RendererOptions renderer;
  renderer.elevation_rays = 256;
  renderer.azimuth_subsamples = 1;  // rays in the centre plane only
  RenderedFrame frame;
  RenderSonarFrame(scene, sonar, pose, renderer, &frame);
  const SurfacePolylines surface =
      TraceSensedSurface(scene, sonar, pose, SensedSurfaceOptions());
  FrameMetrics m;
  std::string error;
  ASSERT_TRUE(EvaluateFrame(sonar, "flat", frame.elevation_rad,
                            frame.elevation_rad, &surface, EvalOptions(), &m,
                            &error))
      << error;
  EXPECT_GT(m.cloud.fscores[0].precision, 0.98);
  EXPECT_GT(m.cloud.fscores[0].recall, 0.55);
  EXPECT_LT(m.cloud.fscores[0].recall, 0.66);
  EXPECT_GT(m.cloud.fscores[1].precision, 0.98);
  EXPECT_GT(m.cloud.fscores[1].recall, 0.98);
  Image off = frame.elevation_rad;
  for (size_t k = 0; k < off.size(); ++k) off.data()[k] += 0.002f;
  ASSERT_TRUE(EvaluateFrame(sonar, "flat", off, frame.elevation_rad, &surface,
                            EvalOptions(), &m, &error))
      << error;
  // 2 mrad is 3.4-6.8 mm off at horizontal distances of 1.7-3.4 m.
  EXPECT_EQ(m.cloud.fscores[0].fscore, 0.0);
  EXPECT_LT(m.cloud.fscores[1].fscore, 0.05);
}

// A box casts a shadow: no vertex lies in it, and the polyline of a beam
// that crosses the box breaks at its edges instead of bridging the shadow.
TEST(SensedSurfaceTest, ShadowsAreAbsentAndBreakThePolylines) {
  const SonarModel sonar(SmallSonar());
  const Mount mount = FitMount(sonar.geometry(), 1.0);
  const Rigid3d pose = MountedPose(mount, 2.0, 4.0, 0.0, 0.0);
  Scene scene = FlatScene();
  // 0.15 m tall, 0.2 m deep, across the whole fan 2.3-2.5 m ahead.
  const double tall = 0.15;
  scene.AddObjectOnSeabed(SceneObject::Kind::kBox, 2.0 + 2.4, 4.0,
                          Eigen::Vector3d(0.2, 1.5, tall), 0.0, 0.8);
  const SurfacePolylines s =
      TraceSensedSurface(scene, sonar, pose, SensedSurfaceOptions());
  // Rays over the box's far top edge (2.5 m ahead) meet the seabed at
  // 2.5 h / (h - tall) = 2.93 m ahead: the seabed between is hidden.
  const double shadow_end =
      2.0 + 2.5 * mount.height_m / (mount.height_m - tall);
  int in_shadow = 0, after_shadow = 0;
  for (const Eigen::Vector3f& v : s.vertices) {
    const Eigen::Vector3d w = World(pose, v);
    if (std::abs(w.z()) > 1e-4) continue;  // not on the seabed
    if (w.x() > 4.5 + 0.005 && w.x() < shadow_end - 0.005) ++in_shadow;
    if (w.x() > shadow_end + 0.005) ++after_shadow;
  }
  EXPECT_EQ(in_shadow, 0);
  EXPECT_GT(after_shadow, 16 * 20);
  // Every beam sees seabed, box, seabed: at least 3 polylines.
  EXPECT_GE(s.vertices.size() - s.edges.size(), 3u * 16);
  for (const auto& [a, b] : s.edges) {
    ASSERT_LT((World(pose, s.vertices[a]) - World(pose, s.vertices[b])).norm(),
              0.1)
        << "an edge bridges a gap";
  }
}

TEST(SensedSurfaceTest, CheckNamesTheField) {
  SensedSurfaceOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error));
  options.elevation_rays = 1;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("elevation_rays"), std::string::npos);
}

}  // namespace
}  // namespace fls3d
