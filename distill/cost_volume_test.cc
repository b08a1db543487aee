// The cost volume a triplet network computes in TorchScript (eae_net.h)
// against the same volume built from the solver's warp and sampler.
#include <gtest/gtest.h>

#include "distill/eae_net.h"
#include "distill/torch_warp.h"
#include "distill/triplet_tensors.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/bilinear_sampler.h"
#include "solver/inverse_warp.h"

namespace fls3d {
namespace {

// The reference, from the solver's own warp (solver/inverse_warp.h) and
// sampler: for each block of stride x stride pixels, its centre warped at
// each hypothesis, the block-averaged source sampled there.
torch::Tensor ReferenceCostVolume(const SonarModel& sonar,
                                  const torch::Tensor& target,
                                  const torch::Tensor& sources,
                                  const std::vector<Rigid3d>& motions, int k,
                                  int stride) {
  const int hb = sonar.rows() / stride, wb = sonar.cols() / stride;
  auto pool = [&](const torch::Tensor& image) {  // (1, H, W) -> Image
    const torch::Tensor p =
        torch::avg_pool2d(image.unsqueeze(0), {stride, stride})[0][0]
            .contiguous();
    Image out(hb, wb);
    std::copy(p.data_ptr<float>(), p.data_ptr<float>() + hb * wb, out.data());
    return out;
  };
  const Image pooled_target = pool(target);
  const double b = sonar.max_elevation_rad(), step = 2.0 * b / k;
  const double centre = 0.5 * (stride - 1);
  torch::Tensor out =
      torch::empty({static_cast<int64_t>(motions.size()) * k, hb, wb});
  for (size_t s = 0; s < motions.size(); ++s) {
    const Image pooled_source = pool(sources[s]);
    const InverseWarp warp(sonar, motions[s]);
    for (int i = 0; i < k; ++i) {
      const double phi = -b + (i + 0.5) * step;
      for (int r = 0; r < hb; ++r) {
        for (int c = 0; c < wb; ++c) {
          const WarpedPixel<double> w =
              warp.Warp(stride * r + centre, stride * c + centre, phi);
          const double value =
              SampleBilinear(pooled_source, (w.row - centre) / stride,
                             (w.col - centre) / stride);
          out[s * k + i][r][c] =
              w.inside ? std::abs(value - pooled_target(r, c)) : 1.0;
        }
      }
    }
  }
  return out;
}

struct Triplet3 {
  std::unique_ptr<SonarModel> sonar;
  torch::Tensor target, sources, truth;
  std::vector<Rigid3d> motions;
  Mask mask;
};

Triplet3 LoadSampleWx(const std::vector<double>& beam_angles_deg = {}) {
  Sequence sequence;
  std::string error;
  CHECK(LoadSequence(std::string(FLS3D_SOURCE_DIR) + "/datasets/sample",
                     &sequence, &error))
      << error;
  if (!beam_angles_deg.empty())
    sequence.sonar.beam_angles_deg = beam_angles_deg;
  Triplet3 t;
  t.sonar = std::make_unique<SonarModel>(sequence.sonar);
  TripletData data;
  for (const Triplet& triplet : sequence.triplets) {
    if (triplet.target != "000000") continue;
    CHECK(LoadTripletData(sequence, triplet, *t.sonar, &data, &error)) << error;
  }
  std::vector<torch::Tensor> sources;
  for (const ElevationSource& s : data.problem.sources) {
    t.motions.push_back(s.source_from_target);
    sources.push_back(ImageTensor(s.image));
  }
  t.target = ImageTensor(data.problem.target);
  t.sources = torch::stack(sources);  // (S, 1, H, W)
  t.truth = ImageTensor(data.truth_elevation_rad)[0].to(torch::kFloat64);
  t.mask = data.problem.mask;
  return t;
}

torch::Tensor NetworkCostVolume(const Triplet3& t, int k, int stride = 1) {
  EaeNetOptions options;
  options.base_channels = 2;
  options.levels = 1;
  options.input_stride = stride;
  options.num_sources = static_cast<int>(t.motions.size());
  options.hypotheses = k;
  torch::jit::Module net = BuildEaeNet(options, t.sonar->geometry());
  torch::Tensor rotation, translation;
  MotionTensors(t.motions, &rotation, &translation);
  return RunCostVolume(net, t.target.unsqueeze(0),
                       t.sources.squeeze(1).unsqueeze(0), rotation.unsqueeze(0),
                       translation.unsqueeze(0))[0];
}

void ExpectSameVolume(const Triplet3& t, int k, int stride) {
  const torch::Tensor ours = NetworkCostVolume(t, k, stride);
  const torch::Tensor reference =
      ReferenceCostVolume(*t.sonar, t.target, t.sources, t.motions, k, stride);
  ASSERT_EQ(ours.sizes(), reference.sizes());
  const torch::Tensor gap = (ours - reference).abs();
  // Float rounding of the geometry can move a pixel across the fan's edge:
  // allow a handful of flipped inside flags, nothing else.
  EXPECT_LT(gap.gt(1e-3).sum().item<int>(), 5) << gap.max().item<double>();
  EXPECT_LT(gap.median().item<double>(), 1e-5);
  EXPECT_LT(gap.le(1e-3).logical_not().to(torch::kFloat).mean().item<double>(),
            1e-3);
}

TEST(CostVolumeTest, TheNetworksVolumeEqualsTheSolversWarpWithUniformBeams) {
  ExpectSameVolume(LoadSampleWx(), 8, 1);
  ExpectSameVolume(LoadSampleWx(), 8, 2);
}

TEST(CostVolumeTest, TheNetworksVolumeEqualsTheSolversWarpWithABeamTable) {
  // 32 beams, denser at the centre, as ARIS beam tables are.
  std::vector<double> beams;
  for (int j = 0; j < 32; ++j) {
    const double u = (j + 0.5) / 32.0 * 2.0 - 1.0;  // (-1, 1)
    beams.push_back(15.0 * u * (0.6 + 0.4 * u * u));
  }
  ExpectSameVolume(LoadSampleWx(beams), 8, 1);
  ExpectSameVolume(LoadSampleWx(beams), 8, 2);
}

TEST(CostVolumeTest, IdentityMotionCostsTheSameForEveryHypothesis) {
  Triplet3 t = LoadSampleWx();
  t.motions = {Rigid3d()};
  t.sources = t.sources.narrow(0, 0, 1);
  const torch::Tensor cost = NetworkCostVolume(t, 8);
  const torch::Tensor expected = (t.sources[0] - t.target).abs()[0];
  for (int k = 0; k < 8; ++k) {
    EXPECT_TRUE(torch::allclose(cost[k], expected, 1e-5, 2e-5)) << k;
  }
}

// On the shipped w_x triplet the cheapest hypothesis, after averaging the
// cost over small windows as the solver's sweep does, lies near the ground
// truth: the volume carries the parallax.
TEST(CostVolumeTest, TheCheapestHypothesisFollowsTheTruthOnTheWxSample) {
  const Triplet3 t = LoadSampleWx();
  const int k = 16;
  const torch::Tensor cost = NetworkCostVolume(t, k);
  const torch::Tensor summed = cost.narrow(0, 0, k) + cost.narrow(0, k, k);
  const torch::Tensor smoothed =
      torch::avg_pool2d(summed.unsqueeze(0), {9, 5}, {1, 1}, {4, 2})[0];
  const double b = t.sonar->max_elevation_rad(), step = 2.0 * b / k;
  const torch::Tensor estimate =
      -b + (smoothed.argmin(0).to(torch::kFloat64) + 0.5) * step;
  torch::Tensor m =
      torch::zeros({t.sonar->rows(), t.sonar->cols()}, torch::kBool);
  for (int i = 0; i < t.sonar->rows(); ++i) {
    for (int j = 0; j < t.sonar->cols(); ++j) {
      m[i][j] = t.mask[i * t.sonar->cols() + j] != 0 &&
                std::isfinite(t.truth[i][j].item<double>());
    }
  }
  const torch::Tensor error_rad = (estimate - t.truth).abs().masked_select(m);
  ASSERT_GT(error_rad.numel(), 500);
  // A random hypothesis would be off by about a third of the aperture.
  const double median = error_rad.median().item<double>();
  EXPECT_LT(median, 2.0 * step) << "median " << median << " step " << step;
}

}  // namespace
}  // namespace fls3d
