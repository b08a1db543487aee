// Issue 9's speed goal: the distilled network per frame against the solver
// per frame, on this machine, in one run (so that the ratio, not the noisy
// absolute times, is the figure). Sizes 128x32, 256x64 and 512x128; one
// noise-free w_x triplet of the w_x recipe each (bench_sequence.h).
//
//   build-torch/benchmarks/bench_network [--benchmark_filter=512]
//
// BM_NetworkForward: the forward pass alone (what a training pipeline or a
// robot would call). BM_NetworkInferFrame: `fls3d infer`'s per-frame work
// after loading: forward pass, the loss of the prediction on the triplet and
// the flat map's (report fields). BM_SolveFrame: the solver with its
// defaults. The network has the default size (16 channels, 4 levels);
// weights do not change its cost.
#include <benchmark/benchmark.h>
#include <glog/logging.h>

#include <thread>

#include "benchmarks/bench_sequence.h"
#include "distill/eae_net.h"
#include "distill/network_inference.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_solver.h"

namespace fls3d {
namespace {

struct Frame {
  Sequence sequence;
  std::unique_ptr<SonarModel> sonar;
  TripletData data;
};

Frame LoadFrame(int rows, int cols) {
  Frame frame;
  std::string error;
  CHECK(LoadSequence(SimulatedWxSequence(rows, cols), &frame.sequence, &error))
      << error;
  frame.sonar = std::make_unique<SonarModel>(frame.sequence.sonar);
  CHECK(LoadTripletData(frame.sequence, frame.sequence.triplets[0],
                        *frame.sonar, &frame.data, &error))
      << error;
  return frame;
}

void SetThreads() {
  torch::set_num_threads(
      static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

// Args: rows, cols, and optionally base_channels and levels (default net
// otherwise), to size the network against the speed goal.
void BM_NetworkForward(benchmark::State& state) {
  SetThreads();
  const Frame frame = LoadFrame(state.range(0), state.range(1));
  EaeNetOptions options;
  if (state.range(2) > 0) options.base_channels = state.range(2);
  if (state.range(3) > 0) options.levels = state.range(3);
  torch::jit::Module net = BuildEaeNet(options, frame.sequence.sonar);
  net.eval();
  const Image& target = frame.data.problem.target;
  const torch::Tensor image =
      torch::from_blob(const_cast<float*>(target.data()),
                       {1, 1, target.rows(), target.cols()})
          .clone();
  torch::NoGradGuard no_grad;
  RunEaeNet(net, image);  // warm-up: TorchScript and oneDNN set up once
  for (auto _ : state) {
    benchmark::DoNotOptimize(RunEaeNet(net, image));
  }
}

void BM_NetworkInferFrame(benchmark::State& state) {
  SetThreads();
  const Frame frame = LoadFrame(state.range(0), state.range(1));
  torch::jit::Module net = BuildEaeNet(EaeNetOptions(), frame.sequence.sonar);
  const TorchSonarWarp warp(*frame.sonar);
  InferElevation(net, warp, frame.data.problem, SelfSupervisedLossOptions());
  for (auto _ : state) {
    benchmark::DoNotOptimize(InferElevation(net, warp, frame.data.problem,
                                            SelfSupervisedLossOptions()));
  }
}

void BM_SolveFrame(benchmark::State& state) {
  const Frame frame = LoadFrame(state.range(0), state.range(1));
  for (auto _ : state) {
    ElevationSolution solution;
    SolveSummary summary;
    std::string error;
    CHECK(SolveElevation(ElevationSolverOptions(), frame.data.problem,
                         &solution, &summary, &error))
        << error;
  }
}

#define FLS3D_SIZES ->Args({128, 32})->Args({256, 64})->Args({512, 128})
BENCHMARK(BM_NetworkForward)
    ->Args({128, 32, 0, 0})
    ->Args({256, 64, 0, 0})
    ->Args({512, 128, 0, 0})
    ->Args({512, 128, 8, 4})
    ->Args({512, 128, 8, 5})
    ->Args({512, 128, 16, 5})
    ->Args({512, 128, 12, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);
BENCHMARK(BM_NetworkInferFrame)
FLS3D_SIZES->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK(BM_SolveFrame)
FLS3D_SIZES->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
}  // namespace fls3d

BENCHMARK_MAIN();
