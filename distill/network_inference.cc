#include "distill/network_inference.h"

#include <chrono>
#include <limits>
#include <vector>

#include "distill/eae_net.h"

namespace fls3d {
namespace {

torch::Tensor Batch(const Image& image) {
  return torch::from_blob(const_cast<float*>(image.data()),
                          {1, 1, image.rows(), image.cols()}, torch::kFloat32)
      .clone();
}

}  // namespace

NetworkElevation InferElevation(torch::jit::Module& net, const EaeNetInfo& info,
                                const TorchSonarWarp& warp,
                                const ElevationProblemData& problem,
                                const SelfSupervisedLossOptions& loss) {
  torch::NoGradGuard no_grad;
  PrepareTorchRuntime();
  const int rows = problem.target.rows(), cols = problem.target.cols();
  const torch::Tensor target = Batch(problem.target);
  std::vector<Rigid3d> motions;
  std::vector<torch::Tensor> source_images;
  for (const ElevationSource& s : problem.sources) {
    motions.push_back(s.source_from_target);
    source_images.push_back(Batch(s.image)[0]);
  }
  const torch::Tensor sources = torch::stack(source_images);
  const auto start = std::chrono::steady_clock::now();
  torch::Tensor rotation, translation;
  MotionTensors(motions, &rotation, &translation);
  const torch::Tensor prediction =
      info.num_sources == 0
          ? RunEaeNet(net, target)
          : RunEaeNet(net, target, sources.squeeze(1).unsqueeze(0),
                      rotation.unsqueeze(0), translation.unsqueeze(0));
  NetworkElevation out;
  out.inference_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();

  torch::Tensor mask = torch::empty({1, 1, rows, cols});
  float* m = mask.data_ptr<float>();
  for (size_t i = 0; i < problem.mask.size(); ++i) {
    m[i] = problem.mask[i] != 0 ? 1.f : 0.f;
  }
  const double bound = problem.sonar->max_elevation_rad();
  auto score = [&](const torch::Tensor& elevation) {
    std::vector<TorchWarpResult> warped_sources;
    for (size_t s = 0; s < problem.sources.size(); ++s) {
      warped_sources.push_back(
          warp.Warp(elevation, Batch(problem.sources[s].image),
                    rotation.narrow(0, s, 1), translation.narrow(0, s, 1)));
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
