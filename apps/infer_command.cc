// fls3d infer: elevation maps of a sequence's target frames from a distilled
// network (fls3d distill), written as FORMAT.md outputs so that `fls3d eval`
// compares network and solver.
#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <utility>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/frame_solution.h"
#include "apps/model_flag.h"
#include "distill/eae_net.h"
#include "distill/network_inference.h"
#include "io/atomic_file.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "writers/network_outputs.h"

namespace fls3d {

int RunInfer(int /*argc*/, char** /*argv*/) {
  constexpr char kName[] = "infer";
  if (FLAGS_model.empty()) return ReportError(kName, "--model is required");
  if (FLAGS_dataset.empty()) return ReportError(kName, "--dataset is required");
  if (FLAGS_output.empty()) return ReportError(kName, "--output is required");
  if (FLAGS_threads < 0) {
    return ReportError(kName,
                       "flag --threads = " + std::to_string(FLAGS_threads) +
                           " must be >= 0 (0 = one per core)");
  }
  torch::set_num_threads(ThreadsFromFlag(FLAGS_threads));
  std::string error;
  torch::jit::Module net;
  EaeNetInfo info;
  Sequence sequence;
  std::vector<Triplet> triplets;
  if (!LoadEaeNet(FLAGS_model, &net, &info, &error) ||
      !LoadSequence(FLAGS_dataset, &sequence, &error) ||
      !CheckNetFitsSonar(info, sequence.sonar, FLAGS_model, &error) ||
      !SelectTriplets(sequence, FLAGS_frame, &triplets, &error)) {
    return ReportError(kName, error);
  }
  torch::jit::Module inference = InferenceModule(net);
  const SonarModel sonar(sequence.sonar);
  // Every frame's input is read and checked before anything is written (the
  // first frame is kept for the warm-up below).
  TripletData first;
  for (size_t i = 0; i < triplets.size(); ++i) {
    TripletData data;
    if (!LoadTripletData(sequence, triplets[i], sonar, &data, &error)) {
      return ReportError(kName, error);
    }
    if (i == 0) first = std::move(data);
  }
  if (!MakeDirectories(FLAGS_output, &error)) return ReportError(kName, error);
  const TorchSonarWarp warp(sonar);
  // One untimed pass first: TorchScript specializes the graph and oneDNN
  // builds its kernels during the first two runs (about 0.1 s, once per
  // process), which is not a per-frame cost.
  for (int i = 0; i < 2; ++i) {
    InferElevation(inference, info, warp, first.problem,
                   SelfSupervisedLossOptions());
  }
  std::vector<double> inference_seconds;
  for (const Triplet& triplet : triplets) {
    const auto start = std::chrono::steady_clock::now();
    TripletData data;
    if (!LoadTripletData(sequence, triplet, sonar, &data, &error)) {
      return ReportError(kName, error);
    }
    const NetworkElevation result = InferElevation(
        inference, info, warp, data.problem, SelfSupervisedLossOptions());
    NetworkReport report;
    report.frame = triplet.target;
    report.model = FLAGS_model;
    report.num_pixels = result.num_pixels;
    report.initial_cost = result.initial_cost;
    report.final_cost = result.final_cost;
    report.reconstruction_cost = result.reconstruction_cost;
    report.smoothness_cost = result.smoothness_cost;
    report.inference_seconds = result.inference_seconds;
    report.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    if (!WriteNetworkOutputs(FLAGS_output, triplet.target, result.elevation_rad,
                             report, &error)) {
      return ReportError(kName, error);
    }
    inference_seconds.push_back(result.inference_seconds);
    std::cout << triplet.target << ": " << result.num_pixels << " pixels, loss "
              << result.initial_cost << " (flat) -> " << result.final_cost
              << ", forward " << result.inference_seconds * 1e3 << " ms\n";
  }
  std::sort(inference_seconds.begin(), inference_seconds.end());
  std::cout << "fls3d infer: wrote " << triplets.size() << " elevation maps to "
            << FLAGS_output << "; median forward pass "
            << inference_seconds[inference_seconds.size() / 2] * 1e3 << " ms\n";
  return 0;
}

}  // namespace fls3d
