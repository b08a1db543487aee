// Renders one 512 x 128 ARIS-like frame (default RendererOptions: 512
// elevation rays x 4 sub-beams per beam) of a hetero-terrain seabed with
// objects, on all cores and on one. Issue 3's target: <= 1 s per frame.
#include <benchmark/benchmark.h>

#include "datasets/mount.h"
#include "datasets/scene.h"
#include "datasets/sonar_renderer.h"
#include "datasets/terrain.h"

namespace fls3d {
namespace {

const Scene& BenchScene() {
  static const Scene* scene = [] {
    TerrainOptions terrain;
    terrain.extent_m = 10.0;
    auto* s = new Scene(GenerateTerrain(terrain, 301),
                        AlbedoTexture(AlbedoOptions(), 301));
    s->AddObjectOnSeabed(SceneObject::Kind::kBox, 6.5, 5.0,
                         Eigen::Vector3d(0.3, 0.3, 0.2), 0.4, 0.8);
    s->AddObjectOnSeabed(SceneObject::Kind::kRock, 5.8, 4.6,
                         Eigen::Vector3d(0.15, 0.1, 0.08), 0.0, 0.8);
    return s;
  }();
  return *scene;
}

void BM_RenderFrame512x128(benchmark::State& state) {
  const SonarGeometry geometry;  // 512 x 128, ARIS-like
  const SonarModel sonar(geometry);
  const Mount mount = FitMount(geometry);
  const Rigid3d pose = MountedPose(mount, 3.0, 5.0, 0.0, 0.0);
  RendererOptions options;
  options.num_threads = static_cast<int>(state.range(0));
  RenderedFrame frame;
  for (auto _ : state) {
    RenderSonarFrame(BenchScene(), sonar, pose, options, &frame);
    benchmark::DoNotOptimize(frame.intensity.data());
  }
  state.counters["frames_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
// 0 = all cores.
BENCHMARK(BM_RenderFrame512x128)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace fls3d

BENCHMARK_MAIN();
