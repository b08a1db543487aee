// End-to-end: `fls3d eval` on the shipped sample, scoring what `fls3d solve`
// wrote, and its bad-input contract (one-line error, exit 2, no output).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/npy_file.h"
#include "tests/cli_runner.h"

namespace fls3d {
namespace {

const std::string kSample = std::string(FLS3D_SOURCE_DIR) + "/datasets/sample";

class EvalCliTest : public ::testing::Test {
 protected:
  // One solve of both sample triplets for the whole suite.
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("eval"));
    const CliResult r =
        RunFls3d("solve --dataset " + kSample + " --output " + *dir_ + "/pred");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  static std::string Predictions() { return *dir_ + "/pred"; }
  static std::string* dir_;
};
std::string* EvalCliTest::dir_ = nullptr;

TEST_F(EvalCliTest, ScoresTheSolvedSample) {
  const std::string out = *dir_ + "/eval";
  const CliResult r = RunFls3d("eval --dataset " + kSample + " --predictions " +
                               Predictions() + " --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| 000000 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| **median** |"), std::string::npos) << r.out;
  for (const char* file :
       {"eval_frames.csv", "eval_summary.csv", "eval.json", "eval.md"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
  const std::string csv = ReadWholeFile(out + "/eval_frames.csv");
  EXPECT_EQ(csv.rfind("frame,num_truth_pixels,", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  const std::string summary = ReadWholeFile(out + "/eval_summary.csv");
  EXPECT_NE(summary.find("\nmean,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\nmedian,"), std::string::npos) << summary;
  EXPECT_EQ(ReadWholeFile(out + "/eval.md"), r.out);

  const nlohmann::json j =
      nlohmann::json::parse(ReadWholeFile(out + "/eval.json"));
  ASSERT_EQ(j["frames"].size(), 2u);
  EXPECT_EQ(j["options"]["chamfer_scale"].get<double>(), 500.0);
  const nlohmann::json& wx = j["frames"][0];
  const nlohmann::json& tx = j["frames"][1];
  EXPECT_EQ(wx["frame"], "000000");
  // The same MAE as solve's report: one home for the metric.
  const nlohmann::json report = nlohmann::json::parse(
      ReadWholeFile(Predictions() + "/000000.report.json"));
  EXPECT_NEAR(wx["mae_rad"].get<double>(),
              report["ground_truth"]["mae_rad"].get<double>(), 1e-9);
  EXPECT_EQ(wx["num_compared_pixels"].get<int>(),
            report["ground_truth"]["num_pixels"].get<int>());
  EXPECT_GT(wx["num_predicted_points"].get<int>(), 0);
  for (const char* key : {"fscore_1mm", "fscore_3mm", "precision_3mm"}) {
    EXPECT_GE(wx[key].get<double>(), 0.0) << key;
    EXPECT_LE(wx[key].get<double>(), 1.0) << key;
  }
  EXPECT_LE(wx["fscore_1mm"].get<double>(), wx["fscore_3mm"].get<double>());
  // w_x reveals the elevation, t_x does not (the paper's Table II pattern).
  EXPECT_LT(wx["mae_rad"].get<double>(), tx["mae_rad"].get<double>());
  EXPECT_LT(wx["chamfer"].get<double>(), tx["chamfer"].get<double>());
  // The aggregate: the mean of the two frames.
  EXPECT_NEAR(j["aggregate"]["mae_rad"]["mean"].get<double>(),
              0.5 * (wx["mae_rad"].get<double>() + tx["mae_rad"].get<double>()),
              1e-12);
  EXPECT_EQ(j["aggregate"]["mae_rad"]["count"].get<int>(), 2);
}

// The shipped sample has surface/NAME.ply for its targets: eval scores the
// clouds against them and says so; a copy without them falls back to the
// pixel grid and says that is not the paper's measure; a copy with one of
// the two, or a damaged one, is an error naming the file.
TEST_F(EvalCliTest, NamesTheGroundTruthCloudItUsed) {
  const std::string out = *dir_ + "/eval_truth";
  CliResult r = RunFls3d("eval --dataset " + kSample + " --predictions " +
                         Predictions() + " --output " + out + "/surface");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(
      r.out.rfind("Point-cloud ground truth: the dense sensed surface", 0), 0u)
      << r.out;
  nlohmann::json j =
      nlohmann::json::parse(ReadWholeFile(out + "/surface/eval.json"));
  EXPECT_EQ(j["cloud_truth"], "surface");
  const int surface_points = j["frames"][0]["num_truth_points"].get<int>();

  const std::string copy = *dir_ + "/sample_copy";
  std::filesystem::copy(kSample, copy,
                        std::filesystem::copy_options::recursive);
  std::filesystem::remove(copy + "/surface/000001.ply");
  r = RunFls3d("eval --dataset " + copy + " --predictions " + Predictions() +
               " --output " + out + "/mixed");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("000001.ply: missing"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/mixed"));

  std::filesystem::remove_all(copy + "/surface");
  r = RunFls3d("eval --dataset " + copy + " --predictions " + Predictions() +
               " --output " + out + "/grid");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("NOT comparable with the paper's Table II"),
            std::string::npos)
      << r.out;
  j = nlohmann::json::parse(ReadWholeFile(out + "/grid/eval.json"));
  EXPECT_EQ(j["cloud_truth"], "grid");
  // The grid has one point per truth pixel, the surface far more.
  EXPECT_EQ(j["frames"][0]["num_truth_points"].get<int>(),
            j["frames"][0]["num_truth_pixels"].get<int>());
  EXPECT_GT(surface_points, 10 * j["frames"][0]["num_truth_points"].get<int>());

  std::filesystem::create_directories(copy + "/surface");
  std::ofstream(copy + "/surface/000000.ply") << "ply\nformat ascii 1.0\n";
  r = RunFls3d("eval --dataset " + copy + " --predictions " + Predictions() +
               " --frame 000000 --output " + out + "/bad");
  // An unreadable surface is the frame's failure (docs/bad_frames.md): 1.
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("surface/000000.ply"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/bad"));
}

TEST_F(EvalCliTest, OneFrame) {
  const std::string out = *dir_ + "/eval_one";
  const CliResult r =
      RunFls3d("eval --dataset " + kSample + " --predictions " + Predictions() +
               " --frame 000001 --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j =
      nlohmann::json::parse(ReadWholeFile(out + "/eval.json"));
  ASSERT_EQ(j["frames"].size(), 1u);
  EXPECT_EQ(j["frames"][0]["frame"], "000001");
}

TEST_F(EvalCliTest, BadInputIsAOneLineErrorWithoutOutput) {
  const std::string bad = *dir_ + "/bad";
  std::filesystem::create_directories(bad + "/partial");
  std::filesystem::create_directories(bad + "/shape");
  // Only the first frame's prediction.
  std::filesystem::copy_file(Predictions() + "/000000.elevation.npy",
                             bad + "/partial/000000.elevation.npy");
  // Transposed maps: (32, 128) instead of (128, 32).
  std::string error;
  for (const char* name : {"000000", "000001"}) {
    ASSERT_TRUE(WriteNpyFloat32(bad + "/shape/" + name + ".elevation.npy",
                                Image(32, 128, 0.0f), &error))
        << error;
  }
  const std::string ok = "--dataset " + kSample + " --predictions ";
  // Bad frames (docs/bad_frames.md): every frame is evaluated, each failed
  // one is one line naming it, exit 1, and nothing is written. Bad input
  // before the frames: one line, exit 2.
  struct Case {
    std::string args;
    std::string named;
    int exit_code;
    std::vector<std::string> failed_frames;  // empty: an error before them
  };
  const std::vector<Case> cases = {
      {ok + bad + "/partial", "000001.elevation.npy", 1, {"000001"}},
      {ok + bad + "/shape", "shape", 1, {"000000", "000001"}},
      {ok + bad + "/missing", "000000.elevation.npy", 1, {"000000", "000001"}},
      {"--dataset " + kSample, "--predictions", 2, {}},
      {"--dataset " + bad + "/nothing --predictions " + Predictions(),
       "nothing",
       2,
       {}},
      {ok + Predictions() + " --frame nope", "nope", 2, {}},
  };
  for (const Case& c : cases) {
    const std::string out = bad + "/out";
    const CliResult r = RunFls3d("eval " + c.args + " --output " + out);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << ": " << r.err;
    const size_t lines = std::max<size_t>(1, c.failed_frames.size());
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), lines) << r.err;
    EXPECT_NE(r.err.find("fls3d eval: error"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.named), std::string::npos)
        << c.args << ": " << r.err;
    for (const std::string& frame : c.failed_frames) {
      EXPECT_NE(r.err.find("fls3d eval: error: frame " + frame + ": "),
                std::string::npos)
          << c.args << ": " << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

}  // namespace
}  // namespace fls3d
