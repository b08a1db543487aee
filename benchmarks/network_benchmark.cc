// Issue 9's speed goal: the distilled network per frame against the solver
// per frame, on this machine, in one run (so that the ratio, not the noisy
// absolute times, is the figure). Sizes 128x32, 256x64 and 512x128; one
// noise-free w_x triplet of the w_x recipe each (bench_sequence.h).
//
//   build-torch/benchmarks/bench_network [--benchmark_filter=512]
//
// BM_NetworkForward: the network `fls3d distill` trains by default, one
// frame's forward pass including the cost volume it builds from the triplet
// (what a training pipeline or a robot would call). BM_NetworkForwardVariant:
// other sizes and inputs at 512x128. BM_NetworkInferFrame: `fls3d infer`'s
// per-frame work after loading: the forward pass, the loss of the prediction
// on the triplet and the flat map's (report fields). BM_SolveFrame: the
// solver with its defaults. Weights do not change a network's cost.
#include <benchmark/benchmark.h>
#include <glog/logging.h>

#include <thread>

#include "benchmarks/bench_sequence.h"
#include "distill/eae_net.h"
#include "distill/network_inference.h"
#include "distill/triplet_tensors.h"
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
  PrepareTorchRuntime();
}

// The network `fls3d distill` trains by default (its flags' defaults): a
// triplet network, 8 channels, 4 levels, 8 hypotheses, half resolution.
EaeNetOptions DistillDefaults() {
  EaeNetOptions options;
  options.base_channels = 8;
  options.levels = 4;
  options.num_sources = 2;
  options.hypotheses = 8;
  options.input_stride = 2;
  return options;
}

struct Inputs {
  torch::Tensor image, sources, rotation, translation;
};

Inputs NetworkInputs(const Frame& frame) {
  const TripletTensors t = ToTensors(frame.data.problem);
  Inputs in;
  in.image = t.target.unsqueeze(0);
  in.sources = t.sources.squeeze(1).unsqueeze(0);
  in.rotation = t.rotations.unsqueeze(0);
  in.translation = t.translations.unsqueeze(0);
  return in;
}

void RunForward(benchmark::State& state, const EaeNetOptions& options) {
  SetThreads();
  const Frame frame = LoadFrame(state.range(0), state.range(1));
  // What fls3d infer runs: the frozen, optimized module.
  torch::jit::Module net =
      InferenceModule(BuildEaeNet(options, frame.sequence.sonar));
  Inputs in = NetworkInputs(frame);
  if (options.num_sources == 0) in.sources = torch::Tensor();
  torch::NoGradGuard no_grad;
  // Warm-up: TorchScript and oneDNN set up once.
  RunEaeNet(net, in.image, in.sources, in.rotation, in.translation);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        RunEaeNet(net, in.image, in.sources, in.rotation, in.translation));
  }
}

// The default network: cost volume and U-Net.
void BM_NetworkForward(benchmark::State& state) {
  RunForward(state, DistillDefaults());
}

// Variants at 512x128, to size the network against the speed goal. Args:
// rows, cols, base_channels, levels, input_stride, num_sources (0 = image),
// hypotheses.
void BM_NetworkForwardVariant(benchmark::State& state) {
  EaeNetOptions options = DistillDefaults();
  options.base_channels = static_cast<int>(state.range(2));
  options.levels = static_cast<int>(state.range(3));
  options.input_stride = static_cast<int>(state.range(4));
  options.num_sources = static_cast<int>(state.range(5));
  options.hypotheses = static_cast<int>(state.range(6));
  RunForward(state, options);
}

void BM_NetworkInferFrame(benchmark::State& state) {
  SetThreads();
  const Frame frame = LoadFrame(state.range(0), state.range(1));
  const torch::jit::Module trained =
      BuildEaeNet(DistillDefaults(), frame.sequence.sonar);
  EaeNetInfo info;
  std::string error;
  CHECK(ReadEaeNetInfo(trained, &info, &error)) << error;
  torch::jit::Module net = InferenceModule(trained);
  const TorchSonarWarp warp(*frame.sonar);
  InferElevation(net, info, warp, frame.data.problem,
                 SelfSupervisedLossOptions());
  for (auto _ : state) {
    benchmark::DoNotOptimize(InferElevation(net, info, warp, frame.data.problem,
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
FLS3D_SIZES->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_NetworkForwardVariant)
    ->Args({512, 128, 16, 4, 1, 2, 16})
    ->Args({512, 128, 8, 4, 2, 2, 16})
    ->Args({512, 128, 8, 4, 2, 2, 8})
    ->Args({512, 128, 16, 4, 2, 2, 8})
    ->Args({512, 128, 12, 4, 2, 2, 8})
    ->Args({512, 128, 16, 4, 2, 0, 16})
    ->Args({512, 128, 16, 4, 1, 0, 16})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_NetworkInferFrame)
FLS3D_SIZES->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_SolveFrame)
FLS3D_SIZES->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace fls3d

BENCHMARK_MAIN();
