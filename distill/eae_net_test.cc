#include "distill/eae_net.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>

#include "io/atomic_file.h"
#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

SonarGeometry SmallSonar(int rows, int cols) {
  SonarGeometry sonar;
  sonar.num_range_bins = rows;
  sonar.num_beams = cols;
  return sonar;
}

TEST(EaeNetTest, OutputIsInsideTheApertureForAnySize) {
  EaeNetOptions options;
  options.base_channels = 4;
  options.levels = 3;
  // 30 x 10 is not a multiple of 4: forward pads and crops.
  torch::jit::Module net = BuildEaeNet(options, SmallSonar(30, 10));
  const torch::Tensor images = torch::rand({2, 1, 30, 10}) * 3.0;
  const torch::Tensor out = RunEaeNet(net, images);
  ASSERT_EQ(out.sizes(), images.sizes());
  const double bound = DegToRad(14.0) / 2.0;
  EXPECT_LE(out.abs().max().item<double>(), bound);
  EXPECT_TRUE(torch::isfinite(out).all().item<bool>());
}

TEST(EaeNetTest, OutputBiasSetsTheConstantElevation) {
  EaeNetOptions options;
  options.base_channels = 4;
  options.levels = 2;
  torch::jit::Module net = BuildEaeNet(options, SmallSonar(16, 8));
  {
    torch::NoGradGuard no_grad;
    net.attr("out_w").toTensor().zero_();
  }
  SetOutputElevation(&net, -0.05);
  const torch::Tensor out = RunEaeNet(net, torch::rand({1, 1, 16, 8}));
  EXPECT_NEAR(out.min().item<double>(), -0.05, 1e-5);
  EXPECT_NEAR(out.max().item<double>(), -0.05, 1e-5);
}

TEST(EaeNetTest, LearnsARangeDependentElevation) {
  // A seafloor-like map: elevation falls with range. The coordinate channels
  // make it learnable from any image.
  EaeNetOptions options;
  options.base_channels = 4;
  options.levels = 2;
  torch::jit::Module net = BuildEaeNet(options, SmallSonar(16, 8));
  const torch::Tensor rows =
      torch::linspace(0.1, -0.1, 16).view({1, 1, 16, 1}).expand({4, 1, 16, 8});
  const torch::Tensor images = torch::rand({4, 1, 16, 8});
  torch::optim::Adam adam(NetParameters(net), torch::optim::AdamOptions(1e-2));
  double first = 0.0, last = 0.0;
  for (int step = 0; step < 150; ++step) {
    const torch::Tensor loss = (RunEaeNet(net, images) - rows).abs().mean();
    if (step == 0) first = loss.item<double>();
    last = loss.item<double>();
    adam.zero_grad();
    loss.backward();
    adam.step();
  }
  EXPECT_LT(last, 0.2 * first) << "first " << first << " last " << last;
}

class EaeNetFileTest : public TempDirTest {};

TEST_F(EaeNetFileTest, SavedModelLoadsWithItsAttributesAndSameOutput) {
  EaeNetOptions options;
  options.base_channels = 4;
  options.levels = 3;
  torch::jit::Module net = BuildEaeNet(options, SmallSonar(16, 8));
  const std::string path = Path("model.pt");
  std::string error;
  ASSERT_TRUE(SaveEaeNet(net, path, &error)) << error;
  torch::jit::Module loaded;
  EaeNetInfo info;
  ASSERT_TRUE(LoadEaeNet(path, &loaded, &info, &error)) << error;
  EXPECT_EQ(info.version, kEaeNetVersion);
  EXPECT_EQ(info.base_channels, 4);
  EXPECT_EQ(info.levels, 3);
  EXPECT_EQ(info.rows, 16);
  EXPECT_EQ(info.cols, 8);
  EXPECT_NEAR(info.max_elevation_rad, DegToRad(7.0), 1e-9);
  EXPECT_GT(info.num_parameters, 100);
  const torch::Tensor images = torch::rand({1, 1, 16, 8});
  EXPECT_TRUE(
      torch::allclose(RunEaeNet(net, images), RunEaeNet(loaded, images)));
  EXPECT_TRUE(CheckNetFitsSonar(info, SmallSonar(16, 8), path, &error));
  EXPECT_FALSE(CheckNetFitsSonar(info, SmallSonar(32, 8), path, &error));
  EXPECT_NE(error.find("num_range_bins"), std::string::npos) << error;
}

TEST_F(EaeNetFileTest, BadModelFilesAreErrorsNamingTheFile) {
  std::string error;
  torch::jit::Module net;
  EaeNetInfo info;
  const std::string missing = Path("missing.pt");
  EXPECT_FALSE(LoadEaeNet(missing, &net, &info, &error));
  EXPECT_NE(error.find(missing), std::string::npos) << error;
  const std::string garbage = Path("garbage.pt");
  ASSERT_TRUE(WriteFileAtomically(garbage, "not a model", &error));
  EXPECT_FALSE(LoadEaeNet(garbage, &net, &info, &error));
  EXPECT_NE(error.find(garbage), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  // A TorchScript module that is not ours.
  torch::jit::Module other("Other");
  other.define("def forward(self, x):\n    return x\n");
  const std::string foreign = Path("foreign.pt");
  std::ostringstream bytes;
  other.save(bytes);
  ASSERT_TRUE(WriteFileAtomically(foreign, bytes.str(), &error));
  EXPECT_FALSE(LoadEaeNet(foreign, &net, &info, &error));
  EXPECT_NE(error.find("not a fls3d network"), std::string::npos) << error;
}

TEST(EaeNetTest, OptionsCheckNamesTheField) {
  EaeNetOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error));
  options.levels = 0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("levels"), std::string::npos);
  options = EaeNetOptions();
  options.base_channels = 1000;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("base_channels"), std::string::npos);
}

}  // namespace
}  // namespace fls3d

namespace fls3d {
namespace {

TEST(EaeNetTest, TheInferenceModuleGivesTheSameElevations) {
  SonarGeometry sonar;
  sonar.num_range_bins = 32;
  sonar.num_beams = 16;
  for (int sources : {0, 2}) {
    EaeNetOptions options;
    options.base_channels = 4;
    options.levels = 3;
    options.num_sources = sources;
    options.hypotheses = 4;
    options.input_stride = 2;
    torch::jit::Module net = BuildEaeNet(options, sonar);
    net.eval();
    torch::jit::Module fast = InferenceModule(net);
    const torch::Tensor image = torch::rand({1, 1, 32, 16});
    torch::Tensor s, r, t;
    if (sources > 0) {
      s = torch::rand({1, 2, 32, 16});
      r = torch::eye(3).expand({1, 2, 3, 3}).contiguous();
      t = torch::full({1, 2, 3}, 0.01);
    }
    torch::NoGradGuard no_grad;
    EXPECT_TRUE(torch::allclose(RunEaeNet(net, image, s, r, t),
                                RunEaeNet(fast, image, s, r, t), 1e-5, 1e-6))
        << "num_sources " << sources;
  }
}

}  // namespace
}  // namespace fls3d
