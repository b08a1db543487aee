// End-to-end: `fls3d solve` on the shipped sample writes FORMAT.md's outputs
// and rejects bad input with a one-line error and no output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/cli_runner.h"

namespace fls3d {
namespace {

const std::string kSample = std::string(FLS3D_SOURCE_DIR) + "/datasets/sample";

TEST(SolveCliTest, SolvesOneFrameOfTheSample) {
  const std::string out = MakeTempDir("solve") + "/out";
  const CliResult r = RunFls3d("solve --dataset " + kSample +
                               " --frame 000000 --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("000000: termination"), std::string::npos) << r.out;
  for (const char* file : {"000000.elevation.npy", "000000.report.json",
                           "000000.ply", "000000.solve.png"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
  EXPECT_FALSE(std::filesystem::exists(out + "/000001.report.json"));
  const nlohmann::json report =
      nlohmann::json::parse(ReadWholeFile(out + "/000000.report.json"));
  EXPECT_TRUE(report["usable"].get<bool>());
  EXPECT_LE(report["final_cost"].get<double>(),
            report["initial_cost"].get<double>());
  EXPECT_GT(report["pixels"]["solved"].get<int>(), 0);
  // The stages' times: the coarser levels and the self-check counted too.
  EXPECT_GT(report["timings_s"]["pyramid"].get<double>(), 0.0);
  EXPECT_GT(report["timings_s"]["self_check"].get<double>(), 0.0);
  EXPECT_EQ(report["timings_s"]["motion_posterior"].get<double>(), 0.0);
  // The sample's first triplet is a w_x one: solved well below 1 degree.
  EXPECT_LT(report["ground_truth"]["mae_rad"].get<double>(), 0.03);
  // The photometric self-check: a well-solved w_x frame fits (issue 14).
  ASSERT_TRUE(report.contains("fit")) << report.dump();
  EXPECT_GT(report["fit"]["num_pixels"].get<int>(), 0);
  EXPECT_GT(report["fit"]["noise_floor"].get<double>(), 0.0);
  EXPECT_FALSE(report["fit"]["poor"].get<bool>()) << report["fit"].dump();
  EXPECT_EQ(r.out.find("warning:"), std::string::npos) << r.out;
  // .npy: the header's shape is the sample's 128 x 32.
  EXPECT_NE(ReadWholeFile(out + "/000000.elevation.npy").find("(128, 32)"),
            std::string::npos);
}

TEST(SolveCliTest, RefineMotionReportsTheRefinedMotionsAndTheirSigma) {
  const std::string out = MakeTempDir("solve_motion") + "/out";
  const CliResult r =
      RunFls3d("solve --dataset " + kSample + " --frame 000000 --output " +
               out + " --refine_motion --motion_prior_rot_deg 0.2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report =
      nlohmann::json::parse(ReadWholeFile(out + "/000000.report.json"));
  const nlohmann::json& motions = report["refined_motions"];
  ASSERT_EQ(motions.size(), 2u) << report.dump();
  for (const nlohmann::json& m : motions) {
    ASSERT_EQ(m["posterior_sigma"].size(), 6u);
    for (int k = 0; k < 6; ++k) {
      const double prior = m["prior_sigma"][k].get<double>();
      const double posterior = m["posterior_sigma"][k].get<double>();
      EXPECT_NEAR(prior, k < 3 ? 0.2 : 0.005, 1e-12);
      // The data only add information.
      EXPECT_GT(posterior, 0.0);
      EXPECT_LE(posterior, prior * (1.0 + 1e-9));
      const double rho = m["correlation_with_elevation"][k].get<double>();
      EXPECT_GE(rho, 0.0);
      EXPECT_LE(rho, 1.0);
    }
  }
  // A bad prior is a one-line error naming the flag.
  const CliResult bad =
      RunFls3d("solve --dataset " + kSample + " --output " + out +
               "2 --refine_motion "
               "--motion_prior_trans_m 0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("flag --motion_prior_trans_m = 0 must be > 0"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(std::filesystem::exists(out + "2"));
}

// Issue 16: simulate with navigation noise, solve with refine_motion: the
// prior σ comes from frames.csv's σ columns (over the flags), and
// NAME.motion.png shows the correction against frames_true.csv's truth.
TEST(SolveCliTest, NavigationNoiseFromTheSimulatorSetsThePriorPerFrame) {
  const std::string dir = MakeTempDir("solve_pose_noise");
  const CliResult simulated = RunFls3d(
      "simulate --recipe " + std::string(FLS3D_SOURCE_DIR) +
      "/datasets/recipes/sample.json --triplets 1 --pose_noise_rot_deg 0.2 "
      "--pose_noise_trans_m 0.003 --output " +
      dir + "/seq");
  ASSERT_EQ(simulated.exit_code, 0) << simulated.err;
  ASSERT_TRUE(std::filesystem::exists(dir + "/seq/frames_true.csv"));
  const CliResult r = RunFls3d("solve --dataset " + dir + "/seq --output " +
                               dir + "/out --refine_motion --max_iterations 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json report =
      nlohmann::json::parse(ReadWholeFile(dir + "/out/000000.report.json"));
  const nlohmann::json& motions = report["refined_motions"];
  ASSERT_EQ(motions.size(), 2u) << report.dump();
  for (const nlohmann::json& m : motions) {
    for (int k = 0; k < 6; ++k) {
      // Both poses perturbed: σ = √2 σ_frame, not the flags' 0.3° / 5 mm
      // (the report's rotations are in degrees).
      EXPECT_NEAR(m["prior_sigma"][k].get<double>(),
                  std::sqrt(2.0) * (k < 3 ? 0.2 : 0.003), 1e-9)
          << k;
    }
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/000000.motion.png"));
  // Without refine_motion there is no correction to picture.
  const CliResult plain = RunFls3d("solve --dataset " + dir + "/seq --output " +
                                   dir + "/plain --max_iterations 1");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/plain/000000.motion.png"));
}

TEST(SolveCliTest, BadInputIsAOneLineErrorWithoutOutput) {
  const std::string dir = MakeTempDir("solve_bad");
  std::filesystem::copy(kSample, dir + "/seq",
                        std::filesystem::copy_options::recursive);
  // A NaN quaternion component on frame 000001's line.
  std::string frames = ReadWholeFile(dir + "/seq/frames.csv");
  const size_t line = frames.find('\n', frames.find('\n') + 1) + 1;
  const size_t end = frames.find('\n', line);
  const size_t comma = frames.rfind(',', end);
  frames.replace(comma + 1, end - comma - 1, "nan");
  {
    std::ofstream f(dir + "/seq/frames.csv", std::ios::binary);
    f << frames;
  }
  for (const std::string& args :
       {"--dataset " + dir + "/missing", "--dataset " + dir + "/seq",
        "--dataset " + kSample + " --frame nope",
        "--dataset " + kSample + " --beta 2", std::string("--dataset ")}) {
    const std::string out = dir + "/out";
    const CliResult r = RunFls3d("solve " + args + " --output " + out);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fls3d
