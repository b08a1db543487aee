#include "distill/network_inference.h"

#include <chrono>
#include <limits>
#include <vector>

#include "distill/eae_net.h"
#include "distill/triplet_tensors.h"

namespace fls3d {
NetworkElevation InferElevation(torch::jit::Module& net, const EaeNetInfo& info,
                                const TorchSonarWarp& warp,
                                const ElevationProblemData& problem,
                                const SelfSupervisedLossOptions& loss) {
  torch::NoGradGuard no_grad;
  PrepareTorchRuntime();
  const int rows = problem.target.rows(), cols = problem.target.cols();
  // (N = 1, ...) batches of the triplet.
  const TripletTensors t = ToTensors(problem);
  const torch::Tensor target = t.target.unsqueeze(0);
  const torch::Tensor mask = t.mask.unsqueeze(0);
  const auto start = std::chrono::steady_clock::now();
  const torch::Tensor prediction =
      info.num_sources == 0
          ? RunEaeNet(net, target)
          : RunEaeNet(net, target, t.sources.squeeze(1).unsqueeze(0),
                      t.rotations.unsqueeze(0), t.translations.unsqueeze(0));
  NetworkElevation out;
  out.inference_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();

  const double bound = problem.sonar->max_elevation_rad();
  auto score = [&](const torch::Tensor& elevation) {
    std::vector<TorchWarpResult> warped_sources;
    for (size_t s = 0; s < problem.sources.size(); ++s) {
      warped_sources.push_back(warp.Warp(elevation, t.sources.narrow(0, s, 1),
                                         t.rotations.narrow(0, s, 1),
                                         t.translations.narrow(0, s, 1)));
    }
    return SelfSupervisedLoss(target, mask, warped_sources, elevation, bound,
                              loss);
  };
  const SelfSupervisedLossTerms flat = score(torch::zeros_like(prediction));
  const SelfSupervisedLossTerms terms = score(prediction);
  out.initial_cost = flat.total.item<double>();
  out.final_cost = terms.total.item<double>();
  out.reconstruction_cost = terms.reconstruction.item<double>();
  out.smoothness_cost = terms.smoothness.item<double>();

  out.elevation_rad =
      Image(rows, cols, std::numeric_limits<float>::quiet_NaN());
  const torch::Tensor p = prediction.contiguous();
  const float* values = p.data_ptr<float>();
  for (int i = 0; i < rows * cols; ++i) {
    if (problem.mask[i] != 0) {
      out.elevation_rad.data()[i] = values[i];
      ++out.num_pixels;
    }
  }
  return out;
}

}  // namespace fls3d
