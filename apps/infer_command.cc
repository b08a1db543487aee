// fls3d infer: elevation maps of a sequence's target frames from a distilled
// network (fls3d distill), written as FORMAT.md outputs so that `fls3d eval`
// compares network and solver.
#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <iostream>

#include "apps/command.h"
#include "apps/flag_options.h"
#include "apps/flags.h"
#include "distill/eae_net.h"
#include "distill/network_inference.h"
#include "io/atomic_file.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "writers/network_outputs.h"

namespace fls3d {
namespace {

constexpr char kName[] = "infer";

// One frame: its triplet in, NAME.elevation.npy and NAME.report.json out.
bool InferTriplet(torch::jit::Module& inference, const EaeNetInfo& info,
                  const TorchSonarWarp& warp, const Sequence& sequence,
                  const SonarModel& sonar, const Triplet& triplet,
                  NetworkElevation* result, std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  TripletData data;
  if (!LoadTripletData(sequence, triplet, sonar, &data, error)) return false;
  *result = InferElevation(inference, info, warp, data.problem,
                           SelfSupervisedLossOptions());
  NetworkReport report;
  report.frame = triplet.target;
  report.model = FLAGS_model;
  report.num_pixels = result->num_pixels;
  report.initial_cost = result->initial_cost;
  report.final_cost = result->final_cost;
  report.reconstruction_cost = result->reconstruction_cost;
  report.smoothness_cost = result->smoothness_cost;
  report.inference_seconds = result->inference_seconds;
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return WriteNetworkOutputs(FLAGS_output, triplet.target,
                             result->elevation_rad, report, error);
}

// Two untimed passes on the first frame that loads: TorchScript specializes
// the graph and oneDNN builds its kernels during the first two runs (about
// 0.1 s, once per process), which is not a per-frame cost.
void WarmUp(torch::jit::Module& inference, const EaeNetInfo& info,
            const TorchSonarWarp& warp, const Sequence& sequence,
            const SonarModel& sonar, const std::vector<Triplet>& triplets) {
  for (const Triplet& triplet : triplets) {
    TripletData data;
    std::string ignored;  // the frame's own pass reports it
    if (!LoadTripletData(sequence, triplet, sonar, &data, &ignored)) continue;
    for (int i = 0; i < 2; ++i) {
      InferElevation(inference, info, warp, data.problem,
                     SelfSupervisedLossOptions());
    }
    return;
  }
}

}  // namespace

int RunInfer(int /*argc*/, char** /*argv*/) {
  std::string error;
  if (!RequireFlags({"model", "dataset", "output"}, &error)) {
    return ReportError(kName, error);
  }
  torch::set_num_threads(ThreadsFromFlags());
  torch::jit::Module net;
  EaeNetInfo info;
  Sequence sequence;
  std::vector<Triplet> triplets;
  if (!LoadEaeNet(FLAGS_model, &net, &info, &error) ||
      !LoadSequence(FLAGS_dataset, &sequence, &error) ||
      !CheckNetFitsSonar(info, sequence.sonar, FLAGS_model, &error) ||
      !SelectTriplets(sequence, FLAGS_frame, &triplets, &error) ||
      !MakeDirectories(FLAGS_output, &error)) {
    return ReportError(kName, error);
  }
  torch::jit::Module inference = InferenceModule(net);
  const SonarModel sonar(sequence.sonar);
  const TorchSonarWarp warp(sonar);
  WarmUp(inference, info, warp, sequence, sonar, triplets);
  std::vector<double> inference_seconds;
  int failures = 0;
  for (const Triplet& triplet : triplets) {
    NetworkElevation result;
    if (!InferTriplet(inference, info, warp, sequence, sonar, triplet, &result,
                      &error)) {
      ReportFrameError(kName, triplet.target, error);
      ++failures;
      continue;
    }
    inference_seconds.push_back(result.inference_seconds);
    std::cout << triplet.target << ": " << result.num_pixels << " pixels, loss "
              << result.initial_cost << " (flat) -> " << result.final_cost
              << ", forward " << result.inference_seconds * 1e3 << " ms\n";
  }
  std::cout << "fls3d infer: wrote " << inference_seconds.size();
  if (failures > 0) std::cout << " of " << triplets.size();
  std::cout << " elevation maps to " << FLAGS_output;
  if (!inference_seconds.empty()) {
    std::sort(inference_seconds.begin(), inference_seconds.end());
    std::cout << "; median forward pass "
              << inference_seconds[inference_seconds.size() / 2] * 1e3 << " ms";
  }
  std::cout << "\n";
  return FramesExitCode(failures);
}

}  // namespace fls3d
