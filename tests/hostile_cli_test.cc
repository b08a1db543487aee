// End-to-end regressions of issue 21 ("hostile input"): each case as the
// user met it, through the fls3d binary. Cases 1-4 and the parsers' own
// rules have unit tests beside their code (label/, io/).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "io/npy_file.h"
#include "tests/cli_runner.h"

namespace fls3d {
namespace {

namespace fs = std::filesystem;

const std::string kSample = std::string(FLS3D_SOURCE_DIR) + "/datasets/sample";
const std::string kRecipe =
    std::string(FLS3D_SOURCE_DIR) + "/datasets/recipes/sample.json";

int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

class HostileCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = MakeTempDir("hostile");
    seq_ = dir_ + "/seq";
    fs::copy(kSample, seq_, fs::copy_options::recursive);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A refusal: exit 2, one line naming `part`, no output folder.
  void ExpectRefused(const std::string& args, const std::string& part) {
    const std::string out = dir_ + "/out";
    const CliResult r = RunFls3d(args + " --output " + out);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(Lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }

  void WriteTruth(const std::string& frame, float value) {
    std::string error;
    ASSERT_TRUE(WriteNpyFloat32(seq_ + "/elevation/" + frame + ".npy",
                                Image(128, 32, value), &error))
        << error;
  }

  std::string dir_, seq_;
};

// Cases 5 and 16: one rule for --threads in every command.
TEST_F(HostileCliTest, ThreadsHaveOneBoundedRuleEverywhere) {
  const std::string bound =
      std::to_string(8 * std::max(1u, std::thread::hardware_concurrency()));
  for (const std::string& command :
       {"solve --dataset " + seq_, "diagnose --dataset " + seq_,
        "filter --dataset " + seq_, "label --dataset " + seq_,
        "simulate --recipe " + kRecipe}) {
    for (const char* threads : {"-1", "100000"}) {
      ExpectRefused(command + " --threads " + threads,
                    "flag --threads = " + std::string(threads) +
                        " must be in [0, " + bound + "] (0 = one per core");
    }
  }
}

// Cases 6 and 7: sizes that drive allocations are bounded up front.
TEST_F(HostileCliTest, HugeSizesAreRefusedBeforeAllocating) {
  ExpectRefused("solve --dataset " + seq_ + " --sweep_hypotheses 100000000",
                "flag --sweep_hypotheses = 100000000 must be in [2, 1000]");
  ExpectRefused("label --dataset " + seq_ + " --sweep_hypotheses 1000000",
                "flag --sweep_hypotheses = 1000000 must be in [2, 1000]");
  ExpectRefused("simulate --recipe " + kRecipe + " --triplets 2000000000",
                "flag --triplets = 2000000000 must be in [0, 100000]");
  nlohmann::json recipe = nlohmann::json::parse(ReadWholeFile(kRecipe));
  recipe["sonar"]["num_range_bins"] = 1e9;
  std::ofstream(dir_ + "/big.json") << recipe.dump();
  ExpectRefused("simulate --recipe " + dir_ + "/big.json",
                "sonar: key 'num_range_bins': value 1000000000 must be in "
                "[2, 16384]");
  nlohmann::json sonar =
      nlohmann::json::parse(ReadWholeFile(kSample + "/sonar.json"));
  sonar["num_range_bins"] = 1000000000;
  std::ofstream(dir_ + "/sonar.json") << sonar.dump();
  ExpectRefused("motion-field --sonar " + dir_ + "/sonar.json",
                "value 1000000000 must be in [2, 16384]");
}

// Case 8: a FIFO in place of a file was opened blocking, forever.
TEST_F(HostileCliTest, AFifoInPlaceOfAFileIsRefusedAtOnce) {
  for (const char* file : {"sonar.json", "frames.csv"}) {
    fs::copy(seq_ + "/" + file, dir_ + "/saved");
    fs::remove(seq_ + "/" + file);
    ASSERT_EQ(::mkfifo((seq_ + "/" + file).c_str(), 0644), 0);
    ExpectRefused("solve --dataset " + seq_,
                  std::string(file) + ": not a regular file");
    fs::remove(seq_ + "/" + file);
    fs::rename(dir_ + "/saved", seq_ + "/" + file);
  }
  // An image: that frame fails, with the same message.
  fs::remove(seq_ + "/images/000000_prev.png");
  ASSERT_EQ(::mkfifo((seq_ + "/images/000000_prev.png").c_str(), 0644), 0);
  const CliResult r =
      RunFls3d("solve --dataset " + seq_ + " --output " + dir_ + "/o");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("000000_prev.png: not a regular file"),
            std::string::npos)
      << r.err;
}

// Case 9: a huge junk line was echoed whole in the error.
TEST_F(HostileCliTest, AJunkLineIsQuotedInShort) {
  std::ofstream(seq_ + "/frames.csv", std::ios::app)
      << std::string(1 << 20, 'x') << "\n";
  const std::string out = dir_ + "/out";
  const CliResult r =
      RunFls3d("solve --dataset " + seq_ + " --output " + dir_ + "/out");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(Lines(r.err), 1);
  EXPECT_LT(r.err.size(), 400u) << r.err.substr(0, 400);
  EXPECT_NE(r.err.find("... (1048576 characters)"), std::string::npos)
      << r.err.substr(0, 400);
}

// Case 10: all-NaN (or, before, +inf) truth read "MAE 0 rad over 0 pixels".
// Case 11: diagnose refused all-NaN truth that filter and label accept.
TEST_F(HostileCliTest, AllNanTruthIsUndefinedNotZeroAndAcceptedByAll) {
  WriteTruth("000000", std::nanf(""));
  const std::string args = " --dataset " + seq_ + " --frame 000000 --output ";
  const CliResult solve = RunFls3d("solve" + args + dir_ + "/solve");
  ASSERT_EQ(solve.exit_code, 0) << solve.err;
  EXPECT_NE(solve.out.find("MAE undefined: none of the 0 pixels"),
            std::string::npos)
      << solve.out;
  const nlohmann::json report =
      nlohmann::json::parse(ReadWholeFile(dir_ + "/solve/000000.report.json"));
  EXPECT_TRUE(report["ground_truth"]["mae_rad"].is_null()) << report.dump();
  EXPECT_EQ(report["ground_truth"]["num_pixels"], 0);
  const CliResult diagnose = RunFls3d("diagnose" + args + dir_ + "/diagnose");
  EXPECT_EQ(diagnose.exit_code, 0) << diagnose.err;
  EXPECT_NE(diagnose.out.find("calibration undefined"), std::string::npos)
      << diagnose.out;
  EXPECT_EQ(RunFls3d("filter" + args + dir_ + "/filter").exit_code, 0);
  const nlohmann::json diagnosed = nlohmann::json::parse(
      ReadWholeFile(dir_ + "/diagnose/000000.diagnosis.json"));
  EXPECT_FALSE(diagnosed.contains("calibration")) << diagnosed.dump();
  // label wrote a calibration over no pixel, all zeros: "0% of the errors
  // within 2 sigma", where diagnose says it is undefined.
  const CliResult label = RunFls3d("label" + args + dir_ + "/label");
  ASSERT_EQ(label.exit_code, 0) << label.err;
  const nlohmann::json labelled = nlohmann::json::parse(
      ReadWholeFile(dir_ + "/label/000000.diagnosis.json"));
  EXPECT_FALSE(labelled.contains("calibration")) << labelled.dump();
}

// Case 12: one rule for truth and predictions: NaN = no value, else finite
// and within +-aperture/2.
TEST_F(HostileCliTest, InfiniteOrOutOfApertureElevationsAreErrors) {
  const std::string args = " --dataset " + seq_ + " --frame 000000 --output ";
  for (float bad : {INFINITY, 1e30f, -1.0f}) {
    WriteTruth("000000", bad);
    const CliResult r = RunFls3d("solve" + args + dir_ + "/solve");
    EXPECT_EQ(r.exit_code, 1) << bad;
    EXPECT_NE(r.err.find("elevation/000000.npy: value "), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("elevations are NaN (no value) or within"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir_ + "/solve/000000.report.json"));
  }
  fs::copy(kSample + "/elevation/000000.npy", seq_ + "/elevation/000000.npy",
           fs::copy_options::overwrite_existing);
  // A prediction of 1 rad, beyond the 7 degrees half aperture.
  fs::create_directories(dir_ + "/pred");
  std::string error;
  ASSERT_TRUE(WriteNpyFloat32(dir_ + "/pred/000000.elevation.npy",
                              Image(128, 32, 1.0f), &error));
  const CliResult r =
      RunFls3d("eval --predictions " + dir_ + "/pred" + args + dir_ + "/eval");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("value 1 at (0, 0) is outside the aperture"),
            std::string::npos)
      << r.err;
}

// Case 15: --speckle_sigma=nan silently meant "keep the recipe's value".
TEST_F(HostileCliTest, NanNoiseFlagsAreRefused) {
  ExpectRefused("simulate --recipe " + kRecipe + " --speckle_sigma nan",
                "--speckle_sigma = nan must be a finite number >= 0");
  ExpectRefused("simulate --recipe " + kRecipe + " --gaussian_sigma nan",
                "--gaussian_sigma = nan must be a finite number >= 0");
}

}  // namespace
}  // namespace fls3d
