// End-to-end tests of the optional LibTorch commands (built with
// -DFLS3D_WITH_TORCH=ON): label -> distill -> infer -> eval on the shipped
// sample, bad input, and the README's Python snippet that loads the exported
// TorchScript model (run with Debian's python3-torch when present; required
// when FLS3D_REQUIRE_PYTHON_TORCH is set, as CI's torch job does).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/npy_file.h"
#include "io/png_image.h"
#include "test_support/label_test_util.h"
#include "tests/cli_runner.h"

namespace fls3d {
namespace {

namespace fs = std::filesystem;

class DistillCliTest : public ::testing::Test {
 protected:
  // One labelled sample (a w_x and a t_x triplet, twice) and a small network
  // trained on it, shared by the tests of this suite.
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("distill_cli"));
    MakeSampleCopies(*dir_ + "/seq", 2);
    label_ = RunFls3d("label --dataset " + *dir_ + "/seq --output " + *dir_ +
                      "/labels");
    distill_ =
        RunFls3d("distill --labels " + *dir_ + "/labels --output " + *dir_ +
                 "/model.pt --epochs 6 --finetune_epochs 1 "
                 "--base_channels 4 --levels 3 --val_fraction 0.5");
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static std::string Dir() { return *dir_; }

  static std::string* dir_;
  static CliResult label_, distill_;
};
std::string* DistillCliTest::dir_ = nullptr;
CliResult DistillCliTest::label_;
CliResult DistillCliTest::distill_;

TEST_F(DistillCliTest, LabelDistillInferEvalEndToEnd) {
  ASSERT_EQ(label_.exit_code, 0) << label_.err;
  ASSERT_EQ(distill_.exit_code, 0) << distill_.err;
  EXPECT_NE(distill_.out.find("wrote " + Dir() + "/model.pt"),
            std::string::npos)
      << distill_.out;
  EXPECT_TRUE(fs::exists(Dir() + "/model.pt.history.csv"));
  const CliResult infer =
      RunFls3d("infer --model " + Dir() + "/model.pt --dataset " + Dir() +
               "/seq --output " + Dir() + "/pred");
  ASSERT_EQ(infer.exit_code, 0) << infer.err;
  for (const char* name : {"c0_000000", "c0_000001", "c1_000000"}) {
    const std::string npy = Dir() + "/pred/" + name + ".elevation.npy";
    Image elevation;
    std::string error;
    ASSERT_TRUE(ReadNpyFloat32(npy, 128, 32, &elevation, &error)) << error;
    std::ifstream in(Dir() + "/pred/" + name + ".report.json");
    const nlohmann::json report = nlohmann::json::parse(in);
    EXPECT_EQ(report.at("termination"), "NETWORK_INFERENCE");
    EXPECT_GT(report.at("num_pixels").get<int>(), 0);
    EXPECT_TRUE(std::isfinite(report.at("final_cost").get<double>()));
    EXPECT_GE(report.at("wall_time_s").get<double>(),
              report.at("inference_seconds").get<double>());
  }
  const CliResult eval =
      RunFls3d("eval --dataset " + Dir() + "/seq --predictions " + Dir() +
               "/pred --output " + Dir() + "/eval");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_TRUE(fs::exists(Dir() + "/eval/eval_summary.csv"));
}

TEST_F(DistillCliTest, BadInputIsAOneLineErrorWithoutOutput) {
  ASSERT_EQ(distill_.exit_code, 0) << distill_.err;
  const std::string out = Dir() + "/bad_out";
  CliResult r = RunFls3d("infer --model " + Dir() + "/missing.pt --dataset " +
                         Dir() + "/seq --output " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(Dir() + "/missing.pt"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));

  // A model trained for another sonar size.
  fs::create_directories(Dir() + "/big/images");
  std::ifstream sonar_in(Dir() + "/seq/sonar.json");
  nlohmann::json sonar = nlohmann::json::parse(sonar_in);
  sonar["num_range_bins"] = 256;
  fs::copy(Dir() + "/seq", Dir() + "/big",
           fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  std::ofstream(Dir() + "/big/sonar.json") << sonar.dump();
  r = RunFls3d("infer --model " + Dir() + "/model.pt --dataset " + Dir() +
               "/big --output " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("num_range_bins"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));

  r = RunFls3d("distill --labels " + Dir() + "/nowhere --output " + out +
               "/m.pt");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nowhere/manifest.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  r = RunFls3d("distill --labels " + Dir() + "/labels --epochs -1 --output " +
               out + "/m.pt");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("epochs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// The bad-frame policy (docs/bad_frames.md): infer goes on past a frame it
// cannot read, names it on one line, writes the others and exits 1.
TEST_F(DistillCliTest, InferGoesOnPastABadFrame) {
  ASSERT_EQ(distill_.exit_code, 0) << distill_.err;
  const std::string seq = Dir() + "/seq_bad_frame";
  fs::copy(Dir() + "/seq", seq, fs::copy_options::recursive);
  std::ofstream(seq + "/images/c0_000001.png", std::ios::trunc) << "not a png";
  const std::string out = Dir() + "/pred_bad_frame";
  const CliResult r =
      RunFls3d("infer --model " + Dir() + "/model.pt --dataset " + seq +
               " --output " + out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("fls3d infer: error: frame c0_000001: "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("c0_000001.png"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/c0_000001.elevation.npy"));
  for (const char* name : {"c0_000000", "c1_000000", "c1_000001"}) {
    EXPECT_TRUE(fs::exists(out + "/" + name + ".elevation.npy")) << name;
    EXPECT_TRUE(fs::exists(out + "/" + name + ".report.json")) << name;
  }
}

// The first ```python block after `heading` in README.md.
std::string PythonBlockAfter(const std::string& text,
                             const std::string& heading) {
  const size_t at = text.find(heading);
  if (at == std::string::npos) return "";
  const std::string fence = "```python\n";
  const size_t begin = text.find(fence, at);
  if (begin == std::string::npos) return "";
  const size_t end = text.find("```", begin + fence.size());
  return text.substr(begin + fence.size(), end - begin - fence.size());
}

std::string PythonWithTorch() {
  for (const char* python : {"/usr/bin/python3", "python3"}) {
    const std::string probe =
        std::string(python) + " -c 'import torch, numpy' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return python;
  }
  return "";
}

TEST_F(DistillCliTest, TheReadmeSnippetLoadsTheModelInPython) {
  const std::string snippet = PythonBlockAfter(
      ReadWholeFile(std::string(FLS3D_SOURCE_DIR) + "/README.md"),
      "### Loading the network in Python");
  ASSERT_FALSE(snippet.empty()) << "README.md lost its network snippet";
  const std::string python = PythonWithTorch();
  if (python.empty()) {
    if (std::getenv("FLS3D_REQUIRE_PYTHON_TORCH") != nullptr) {
      FAIL() << "FLS3D_REQUIRE_PYTHON_TORCH is set but no python3 imports "
                "torch and numpy (Debian: apt-get install python3-torch)";
    }
    GTEST_SKIP() << "no python3 with torch (Debian: python3-torch); the "
                    "README snippet was not run";
  }
  ASSERT_EQ(distill_.exit_code, 0) << distill_.err;
  const std::string pred = Dir() + "/pred_py";
  const CliResult infer =
      RunFls3d("infer --model " + Dir() + "/model.pt --dataset " + Dir() +
               "/seq --frame c0_000000 --output " + pred);
  ASSERT_EQ(infer.exit_code, 0) << infer.err;
  // The triplet's images as .npy, for Python to read without an image
  // library.
  for (const char* name : {"c0_000000", "c0_000000_prev", "c0_000000_next"}) {
    Image image;
    std::string error;
    ASSERT_TRUE(ReadPngImage(Dir() + "/seq/images/" + name + ".png", 128, 32,
                             &image, &error))
        << error;
    ASSERT_TRUE(WriteNpyFloat32(Dir() + "/" + name + ".npy", image, &error))
        << error;
  }
  const std::string script = Dir() + "/snippet.py";
  {
    std::ofstream f(script);
    f << snippet << R"(
import sys
model, folder, seq = sys.argv[1], sys.argv[2], sys.argv[4]
names = ["c0_000000", "c0_000000_prev", "c0_000000_next"]
image, prev, next_ = (np.load(f"{folder}/{n}.npy") for n in names)
poses = read_poses(f"{seq}/frames.csv")
motions = [source_from_target(poses, n, names[0]) for n in names[1:]]
elevation = predict_elevation(model, image, [prev, next_], motions)
assert elevation.shape == (128, 32), elevation.shape
ours = np.load(sys.argv[3])
seen = np.isfinite(ours)
assert seen.sum() > 100, seen.sum()
gap = np.abs(elevation[seen] - ours[seen]).max()
assert gap < 1e-5, gap
assert np.abs(elevation).max() <= np.radians(7.0) + 1e-6
print("network snippet ok", int(seen.sum()))
)";
  }
  const std::string command = "cd / && " + python + " " + script + " " + Dir() +
                              "/model.pt " + Dir() + " " + pred +
                              "/c0_000000.elevation.npy " + Dir() + "/seq 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[256];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) output += buffer;
  EXPECT_EQ(::pclose(pipe), 0) << output;
  EXPECT_NE(output.find("network snippet ok"), std::string::npos) << output;
}

}  // namespace
}  // namespace fls3d
