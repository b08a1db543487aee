// End-to-end: `fls3d diagnose` and `fls3d filter` on the shipped sample
// (an ω_x triplet and a degenerate t_x one) write FORMAT.md's outputs, tell
// the two apart, and reject bad input with a one-line error and no output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/elevation_map.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_diagnosis.h"
#include "tests/cli_runner.h"

namespace fls3d {
namespace {

const std::string kSample = std::string(FLS3D_SOURCE_DIR) + "/datasets/sample";

TEST(DiagnoseCliTest, TellsTheRollTripletFromTheSurgeOne) {
  const std::string out = MakeTempDir("diagnose") + "/out";
  const CliResult r =
      RunFls3d("diagnose --dataset " + kSample + " --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* file : {"000000.diagnosis.json", "000000.sigma.npy",
                           "000000.sigma_data.npy", "000000.diagnosis.png",
                           "000000.reliability.png", "000001.diagnosis.json"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + file)) << file;
  }
  const nlohmann::json wx =
      nlohmann::json::parse(ReadWholeFile(out + "/000000.diagnosis.json"));
  const nlohmann::json tx =
      nlohmann::json::parse(ReadWholeFile(out + "/000001.diagnosis.json"));
  // FORMAT.md's fields.
  for (const nlohmann::json* j : {&wx, &tx}) {
    EXPECT_TRUE((*j)["degenerate"].is_boolean());
    EXPECT_GE((*j)["observable_fraction"].get<double>(), 0.0);
    EXPECT_LE((*j)["observable_fraction"].get<double>(), 1.0);
    EXPECT_GT((*j)["num_pixels"].get<int>(), 3000);
    EXPECT_GT((*j)["thresholds"]["observable_sigma_data_rad"].get<double>(),
              0.0);
  }
  EXPECT_FALSE(wx["degenerate"].get<bool>());
  EXPECT_TRUE(tx["degenerate"].get<bool>());
  EXPECT_GT(wx["observable_fraction"].get<double>(),
            10 * tx["observable_fraction"].get<double>() + 0.05);
  EXPECT_EQ(wx["source_motions"][0]["dominant_component"], "wx");
  EXPECT_EQ(tx["source_motions"][0]["verdict"], "degenerate");
  // With ground truth: the truth's diagnosis and the σ calibration.
  EXPECT_EQ(wx["at_truth"]["degenerate"], false);
  EXPECT_GT(wx["calibration"]["within_2_sigma"].get<double>(), 0.5);
  EXPECT_GT(wx["calibration"]["rms_z"].get<double>(), 0.0);
  EXPECT_EQ(wx["calibration"]["bands"].size(), 8u);
  // Where the data cannot tell (the sway), σ says so: errors within 2σ.
  EXPECT_GT(tx["calibration"]["within_2_sigma"].get<double>(), 0.85);
  EXPECT_GT(tx["at_solution"]["median_sigma_rad"].get<double>(),
            3.0 * wx["at_solution"]["median_sigma_rad"].get<double>());
  EXPECT_NE(ReadWholeFile(out + "/000000.sigma.npy").find("(128, 32)"),
            std::string::npos);
}

// The scales' discrepancy (on by default) brings the ω_x frame's σ toward
// calibration against the sample's ground truth (measured: within 2σ 0.79
// and RMS z 1.58 without it, 0.87 and 1.25 with it), and leaves the
// degenerate t_x frame's σ, the bounds' prior, as it was.
TEST(DiagnoseCliTest, ScaleDiscrepancyCalibratesTheRollFrame) {
  const std::string dir = MakeTempDir("diagnose_discrepancy");
  const std::string solved = dir + "/solved";
  ASSERT_EQ(
      RunFls3d("solve --dataset " + kSample + " --output " + solved).exit_code,
      0);
  // The diagnosis.json of frame `frame` of one run with `flags`.
  auto diagnose = [&](const std::string& flags) {
    const std::string out = dir + "/out" + std::to_string(flags.size());
    const CliResult r =
        RunFls3d("diagnose --dataset " + kSample + " --solution " + solved +
                 " --output " + out + " " + flags);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return [out](const std::string& frame) {
      return nlohmann::json::parse(
          ReadWholeFile(out + "/" + frame + ".diagnosis.json"));
    };
  };
  const auto with_d = diagnose("");
  const auto without_d = diagnose("--scale_discrepancy=false");
  const nlohmann::json with = with_d("000000"), without = without_d("000000");
  EXPECT_EQ(with["options"]["scale_discrepancy"], true);
  EXPECT_EQ(without["options"]["scale_discrepancy"], false);
  const double z_with = with["calibration"]["rms_z"].get<double>();
  const double z_without = without["calibration"]["rms_z"].get<double>();
  EXPECT_LT(std::abs(z_with - 1.0), std::abs(z_without - 1.0) - 0.1)
      << z_with << " " << z_without;
  EXPECT_GE(with["calibration"]["within_2_sigma"].get<double>(), 0.85);
  EXPECT_GT(with["calibration"]["within_2_sigma"].get<double>(),
            without["calibration"]["within_2_sigma"].get<double>() + 0.03);
  EXPECT_GT(with["timings_s"]["scale_discrepancy"].get<double>(), 0.0);
  const nlohmann::json tx_with = with_d("000001");
  const nlohmann::json tx_without = without_d("000001");
  EXPECT_EQ(tx_with["at_solution"]["median_sigma_rad"],
            tx_without["at_solution"]["median_sigma_rad"]);
  EXPECT_EQ(tx_with["timings_s"]["scale_discrepancy"].get<double>(), 0.0);
}

TEST(DiagnoseCliTest, FilterWritesOneRowPerTriplet) {
  const std::string dir = MakeTempDir("filter");
  const std::string solved = dir + "/solved";
  ASSERT_EQ(
      RunFls3d("solve --dataset " + kSample + " --output " + solved).exit_code,
      0);
  const CliResult r = RunFls3d("filter --dataset " + kSample + " --solution " +
                               solved + " --output " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = ReadWholeFile(dir + "/filter.csv");
  EXPECT_EQ(csv.find("target,observable_fraction,verdict,dominant_component"),
            0u)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  const size_t wx = csv.find("\n000000,");
  const size_t tx = csv.find("\n000001,");
  ASSERT_NE(wx, std::string::npos);
  ASSERT_NE(tx, std::string::npos);
  EXPECT_NE(csv.substr(tx, 40).find(",degenerate,"), std::string::npos) << csv;
  EXPECT_EQ(csv.substr(wx, 40).find(",degenerate,"), std::string::npos) << csv;
  EXPECT_NE(csv.substr(wx, 60).find(",wx,"), std::string::npos) << csv;
  EXPECT_NE(r.out.find("1 degenerate"), std::string::npos) << r.out;
}

TEST(DiagnoseCliTest, BadInputIsAOneLineErrorWithoutOutput) {
  const std::string dir = MakeTempDir("diagnose_bad");
  // A solution of the wrong shape.
  std::filesystem::create_directories(dir + "/bad_solution");
  {
    std::ofstream f(dir + "/bad_solution/000000.elevation.npy",
                    std::ios::binary);
    f << "not a npy file";
  }
  struct Case {
    std::string args;
    std::string mentions;
  };
  for (const Case& c : std::vector<Case>{
           {"--dataset " + dir + "/missing", "missing"},
           {"--dataset " + kSample + " --frame nope", "nope"},
           {"--dataset " + kSample + " --observable_sigma_fraction 2",
            "observable_sigma_fraction"},
           {"--dataset " + kSample + " --degenerate_below 0.5",
            "effective_from"},
           {"--dataset " + kSample + " --scale_discrepancy_iterations -1",
            "--scale_discrepancy_iterations"},
           {"--dataset " + kSample + " --frame 000000 --solution " + dir +
                "/bad_solution",
            "000000.elevation.npy"}}) {
    for (const char* command : {"diagnose", "filter"}) {
      const std::string out = dir + "/out";
      const CliResult r =
          RunFls3d(std::string(command) + " " + c.args + " --output " + out);
      EXPECT_NE(r.exit_code, 0) << command << " " << c.args;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
          << command << " " << c.args << ": " << r.err;
      EXPECT_NE(r.err.find(c.mentions), std::string::npos)
          << command << " " << c.args << ": " << r.err;
      EXPECT_FALSE(std::filesystem::exists(out + "/000000.diagnosis.json"));
      std::filesystem::remove_all(out);
    }
  }
}

// `solve --beta 0.5` records its options in report.json; `diagnose
// --solution` then linearizes the beta = 0.5 cost (the same diagnosis as the
// library's at beta 0.5, not the default's), and refuses a solve with refined
// motions, naming the file and the key.
TEST(DiagnoseCliTest, SolutionIsDiagnosedWithTheOptionsItWasSolvedWith) {
  const std::string dir = MakeTempDir("diagnose_options");
  const std::string solution = dir + "/solution";
  const CliResult solve =
      RunFls3d("solve --dataset " + kSample + " --frame 000000 --beta 0.5 " +
               "--threads 1 --output " + solution);
  ASSERT_EQ(solve.exit_code, 0) << solve.err;
  const std::string report_path = solution + "/000000.report.json";
  nlohmann::json report = nlohmann::json::parse(ReadWholeFile(report_path));
  ASSERT_EQ(report["options"]["beta"].get<double>(), 0.5);
  const CliResult diagnose =
      RunFls3d("diagnose --dataset " + kSample + " --frame 000000 --solution " +
               solution + " --threads 1 --output " + dir + "/d");
  ASSERT_EQ(diagnose.exit_code, 0) << diagnose.err;
  const nlohmann::json cli =
      nlohmann::json::parse(ReadWholeFile(dir + "/d/000000.diagnosis.json"));

  // The library's diagnosis of the same map under both costs.
  Sequence sequence;
  std::vector<Triplet> triplets;
  TripletData data;
  Image elevation;
  std::string error;
  ASSERT_TRUE(LoadSequence(kSample, &sequence, &error) &&
              SelectTriplets(sequence, "000000", &triplets, &error))
      << error;
  const SonarModel sonar(sequence.sonar);
  ASSERT_TRUE(LoadTripletData(sequence, triplets[0], sonar, &data, &error) &&
              ReadElevationMap(solution + "/000000.elevation.npy",
                               sequence.sonar, &elevation, &error))
      << error;
  auto diagnose_at = [&](double beta) {
    ElevationSolverOptions solver;
    solver.beta = beta;
    solver.num_threads = 1;
    ElevationDiagnosis d;
    EXPECT_TRUE(DiagnoseElevation(DiagnosisOptions(), solver, data.problem,
                                  elevation, &d, &error))
        << error;
    return d;
  };
  const ElevationDiagnosis at_05 = diagnose_at(0.5);
  const ElevationDiagnosis at_03 = diagnose_at(0.3);
  const double cli_sigma = cli["at_solution"]["median_sigma_data_rad"];
  EXPECT_NEAR(cli_sigma, at_05.median_sigma_data_rad,
              1e-9 * at_05.median_sigma_data_rad);
  EXPECT_NEAR(cli["observable_fraction"].get<double>(),
              at_05.observable_fraction, 1e-12);
  // And the two costs tell apart: the test would notice the default.
  EXPECT_GT(std::abs(at_03.median_sigma_data_rad - cli_sigma),
            1e-6 * cli_sigma);

  report["options"]["refine_motion"] = true;
  std::ofstream(report_path, std::ios::trunc) << report.dump(2);
  const CliResult refused =
      RunFls3d("diagnose --dataset " + kSample + " --frame 000000 --solution " +
               solution + " --output " + dir + "/refused");
  EXPECT_EQ(refused.exit_code, 1) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1)
      << refused.err;
  EXPECT_NE(
      refused.err.find(report_path + ": key 'options.refine_motion' is true"),
      std::string::npos)
      << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/refused/000000.diagnosis.json"));
  std::filesystem::remove_all(dir);
}

// Issue 16: with refine_motion the diagnosis says how much elevation error
// the motions' remaining uncertainty implies, and warns when it exceeds the
// images' own median σ (the navigation, not the images, limits the map).
// The implied error scales with the prior's σ (motion_posterior.h): a loose
// prior (1°, 2 cm) must warn, a tight one (0.01°, 0.2 mm) must not.
TEST(DiagnoseCliTest, RefineMotionSaysWhenTheNavigationLimitsTheMap) {
  const std::string dir = MakeTempDir("diagnose_motion");
  struct Case {
    const char* prior;
    bool warns;
  };
  double loose_error = 0.0, tight_error = 0.0;
  for (const Case& c : {Case{"1 --motion_prior_trans_m 0.02", true},
                        Case{"0.01 --motion_prior_trans_m 0.0002", false}}) {
    const std::string out = dir + (c.warns ? "/loose" : "/tight");
    const CliResult r =
        RunFls3d("diagnose --dataset " + kSample + " --frame 000000 --output " +
                 out + " --refine_motion --motion_prior_rot_deg " + c.prior);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json report =
        nlohmann::json::parse(ReadWholeFile(out + "/000000.diagnosis.json"));
    ASSERT_TRUE(report.contains("elevation_error_from_motion")) << r.out;
    const nlohmann::json& e = report["elevation_error_from_motion"];
    const double implied = e["expected_mae_rad"].get<double>();
    EXPECT_GT(implied, 0.0);
    EXPECT_EQ(e["of_component_rad"].size(), 6u);
    const double median_sigma =
        report["at_solution"]["median_sigma_rad"].get<double>();
    EXPECT_EQ(implied > median_sigma, c.warns)
        << implied << " " << median_sigma;
    EXPECT_EQ(r.out.find("warning: frame 000000: the navigation limits") !=
                  std::string::npos,
              c.warns)
        << r.out;
    (c.warns ? loose_error : tight_error) = implied;
  }
  // 100x the prior's σ: far more than 10x the implied error.
  EXPECT_GT(loose_error, 10.0 * tight_error);
  std::filesystem::remove_all(dir);
}

// A diagnosis without ground truth has no reliability diagram: an earlier
// run's diagram in the same folder is removed, not left beside the new
// diagnosis as if it were its own.
TEST(DiagnoseCliTest, NoStaleReliabilityDiagramWithoutTruth) {
  const std::string dir = MakeTempDir("diagnose_stale");
  std::filesystem::copy(kSample, dir + "/seq",
                        std::filesystem::copy_options::recursive);
  const std::string args = "diagnose --dataset " + dir +
                           "/seq --frame 000000 --output " + dir + "/out";
  const CliResult with_truth = RunFls3d(args);
  ASSERT_EQ(with_truth.exit_code, 0) << with_truth.err;
  ASSERT_TRUE(std::filesystem::exists(dir + "/out/000000.reliability.png"));
  std::filesystem::remove_all(dir + "/seq/elevation");
  const CliResult without = RunFls3d(args);
  ASSERT_EQ(without.exit_code, 0) << without.err;
  const nlohmann::json j =
      nlohmann::json::parse(ReadWholeFile(dir + "/out/000000.diagnosis.json"));
  EXPECT_FALSE(j.contains("calibration"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/000000.reliability.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fls3d
