#include "writers/solve_outputs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/npy_file.h"
#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class SolveOutputsTest : public TempDirTest {
 protected:
  // An 8x4 sonar, and a solution of that size at 0.01 rad.
  static SonarGeometry SmallGeometry() {
    SonarGeometry geometry;
    geometry.num_range_bins = 8;
    geometry.num_beams = 4;
    return geometry;
  }
  static ElevationSolution SmallSolution() {
    ElevationSolution solution;
    solution.elevation_rad = Image(8, 4, 0.01f);
    return solution;
  }
};

TEST_F(SolveOutputsTest, WritesTheFourFilesWithConsistentContents) {
  SonarGeometry geometry;
  geometry.num_range_bins = 8;
  geometry.num_beams = 4;
  const SonarModel sonar(geometry);
  Image target(8, 4, 0.5f);
  ElevationSolution solution;
  solution.elevation_rad = Image(8, 4, std::nanf(""));
  solution.elevation_rad(2, 1) = 0.05f;
  solution.elevation_rad(5, 3) = -0.1f;
  solution.num_mask_pixels = 3;
  solution.num_solved_pixels = 2;
  solution.num_unseen_pixels = 1;
  SolveSummary summary;
  summary.termination = "CONVERGENCE";
  summary.initial_cost = 2.0;
  summary.final_cost = 1.0;
  summary.iterations = 7;
  Image truth(8, 4, 0.0f);
  const std::string dir = Path("out");
  std::filesystem::create_directories(dir);
  std::string error;
  ASSERT_TRUE(WriteSolveOutputs(dir, "f1", sonar, target, solution, summary,
                                &truth, ElevationSolverOptions(), &error))
      << error;
  Image back;
  ASSERT_TRUE(ReadNpyFloat32(dir + "/f1.elevation.npy", 8, 4, &back, &error));
  EXPECT_FLOAT_EQ(back(2, 1), 0.05f);
  EXPECT_TRUE(std::isnan(back(0, 0)));
  std::string text;
  ASSERT_TRUE(ReadFileToString(dir + "/f1.report.json", &text, &error));
  const nlohmann::json report = nlohmann::json::parse(text);
  EXPECT_EQ(report["termination"], "CONVERGENCE");
  EXPECT_EQ(report["iterations"], 7);
  EXPECT_DOUBLE_EQ(report["final_cost"].get<double>(), 1.0);
  EXPECT_EQ(report["pixels"]["unseen"], 1);
  EXPECT_EQ(report["ground_truth"]["num_pixels"], 2);
  EXPECT_NEAR(report["ground_truth"]["mae_rad"].get<double>(), 0.075, 1e-6);
  std::string ply;
  ASSERT_TRUE(ReadFileToString(dir + "/f1.ply", &ply, &error));
  EXPECT_NE(ply.find("element vertex 2\n"), std::string::npos);
  const size_t body = ply.find("end_header\n") + 11;
  ASSERT_EQ(ply.size() - body, 2u * 15u);
  float xyz[3];
  std::memcpy(xyz, ply.data() + body, 12);
  const Eigen::Vector3d p =
      PointFromPolar(sonar.RangeOfRow(2.0), sonar.AzimuthOfCol(1.0), 0.05);
  EXPECT_NEAR(xyz[0], p.x(), 1e-5);
  EXPECT_NEAR(xyz[2], p.z(), 1e-5);
  EXPECT_GT(std::filesystem::file_size(dir + "/f1.solve.png"), 100u);
}

// Issue 21, case 4: a full disk left an .elevation.npy without its report.
TEST_F(SolveOutputsTest, AFullDiskWritesNoneOfTheFiles) {
  const SonarModel sonar(SmallGeometry());
  ElevationSolution solution = SmallSolution();
  SolveSummary summary;
  summary.termination = "CONVERGENCE";
  std::string error;
  {
    // The .npy (128 + 8 * 4 * 4 bytes) fits, the picture does not.
    FileSizeLimit full(512);
    EXPECT_FALSE(WriteSolveOutputs(dir_, "f1", sonar, Image(8, 4, 0.5f),
                                   solution, summary, nullptr,
                                   ElevationSolverOptions(), &error));
  }
  EXPECT_TRUE(Contains(error, "write failed")) << error;
  EXPECT_TRUE(Entries(dir_).empty());
  ASSERT_TRUE(WriteSolveOutputs(dir_, "f1", sonar, Image(8, 4, 0.5f), solution,
                                summary, nullptr, ElevationSolverOptions(),
                                &error))
      << error;
  EXPECT_EQ(Entries(dir_).size(), 4u);
}

TEST_F(SolveOutputsTest, TheReportRecordsTheOptionsAndReadsThemBack) {
  ElevationSolverOptions solved;
  solved.beta = 0.5;
  solved.sweep.num_hypotheses = 33;
  solved.linear_solver = LinearSolver::kCgnr;
  solved.sweep.cost = SweepCost::kL1;  // not the default
  solved.photometric_model = false;
  solved.motion_prior_weight = 2.5;
  solved.finer_level_rounds = 3;
  solved.gain_field.beam_regressor_smoothing_px = 6.0;
  // The self-check's thresholds (diagnose --solution's verdict), the
  // sweep's ZNCC window and the motion alignment: in the label fingerprint
  // but were not in the report, so --solution judged with the defaults.
  solved.fit.max_flat_share = 0.5;
  solved.fit.max_scale_ratio = 4.0;
  solved.fit.window_radius = 1;
  solved.sweep.zncc_radius = 3;
  solved.sweep.zncc_min_share = 0.7;
  solved.motion_alignment_iterations = 2;
  solved.motion_alignment_starts_level = false;
  solved.motion_coarsest_level_only = true;
  const std::string path = Path("f1.report.json");
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(
      path,
      SolveReportJson("f1", SolveSummary(), ElevationSolution(), nullptr,
                      &solved),
      &error));
  std::string text;
  ASSERT_TRUE(ReadFileToString(path, &text, &error));
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["options"]["beta"].get<double>(), 0.5);
  EXPECT_EQ(j["options"]["sweep"]["num_hypotheses"].get<int>(), 33);
  EXPECT_FALSE(j["options"].contains("num_threads"));

  ElevationSolverOptions read;
  read.num_threads = 3;  // not recorded: kept
  bool found = false;
  ASSERT_TRUE(ReadSolveReportOptions(path, &read, &found, &error)) << error;
  EXPECT_TRUE(found);
  EXPECT_EQ(read.beta, 0.5);
  EXPECT_EQ(read.sweep.num_hypotheses, 33);
  EXPECT_EQ(read.linear_solver, LinearSolver::kCgnr);
  EXPECT_EQ(j["options"]["linear_solver"], "cgnr");
  EXPECT_EQ(read.sweep.cost, SweepCost::kL1);
  EXPECT_EQ(j["options"]["sweep"]["cost"], "l1");
  EXPECT_FALSE(read.photometric_model);
  EXPECT_EQ(read.motion_prior_weight, 2.5);
  EXPECT_EQ(read.finer_level_rounds, 3);
  EXPECT_EQ(read.gain_field.beam_regressor_smoothing_px, 6.0);
  EXPECT_EQ(j["options"]["finer_level_rounds"].get<int>(), 3);
  EXPECT_EQ(read.fit.max_flat_share, 0.5);
  EXPECT_EQ(read.fit.max_scale_ratio, 4.0);
  EXPECT_EQ(read.fit.window_radius, 1);
  EXPECT_EQ(read.sweep.zncc_radius, 3);
  EXPECT_EQ(read.sweep.zncc_min_share, 0.7);
  EXPECT_EQ(read.motion_alignment_iterations, 2);
  EXPECT_FALSE(read.motion_alignment_starts_level);
  EXPECT_TRUE(read.motion_coarsest_level_only);
  EXPECT_EQ(read.num_threads, 3);
  EXPECT_EQ(SolverOptionsJson(read), SolverOptionsJson(solved));

  // No report, or one without the key: found = false, options untouched.
  ElevationSolverOptions untouched;
  ASSERT_TRUE(ReadSolveReportOptions(Path("none.report.json"), &untouched,
                                     &found, &error));
  EXPECT_FALSE(found);
  ASSERT_TRUE(WriteFileAtomically(Path("old.report.json"), "{\"frame\": \"x\"}",
                                  &error));
  ASSERT_TRUE(ReadSolveReportOptions(Path("old.report.json"), &untouched,
                                     &found, &error));
  EXPECT_FALSE(found);
  EXPECT_EQ(untouched.beta, ElevationSolverOptions().beta);

  // A wrong type, or a value Check() refuses: the file and the key.
  const std::pair<std::string, std::string> bad[] = {
      {"{\"options\": {\"beta\": \"high\"}}",
       "key 'options.beta': expected a number"},
      {"{\"options\": {\"sweep\": {\"num_hypotheses\": 1.5}}}",
       "key 'options.sweep.num_hypotheses': expected an integer"},
      {"{\"options\": {\"beta\": 2}}",
       "key 'options': beta = 2 must be in [0, 1]"},
      {"{\"options\": 3}", "key 'options': expected an object"},
      {"{\"options\": {\"sweep\": {\"cost\": 1}}}",
       "key 'options.sweep.cost': expected a string"},
      {"{\"options\": {\"sweep\": {\"cost\": \"census\"}}}",
       "key 'options': sweep_cost = 'census' must be 'l1' or 'zncc'"},
      {"{\"options\": {\"finer_level_rounds\": 0}}",
       "key 'options': finer_level_rounds = 0 must be in [1, 8]"},
  };
  for (const auto& [json, expected] : bad) {
    ASSERT_TRUE(WriteFileAtomically(path, json, &error));
    ElevationSolverOptions o;
    EXPECT_FALSE(ReadSolveReportOptions(path, &o, &found, &error)) << json;
    EXPECT_EQ(error, path + ": " + expected) << json;
    EXPECT_EQ(o.beta, ElevationSolverOptions().beta);
  }
}

}  // namespace
}  // namespace fls3d

namespace fls3d {
namespace {

// refine_motion's correction picture joins the frame's files, and only then.
TEST_F(SolveOutputsTest, RefinedMotionsAddTheMotionPicture) {
  const SonarModel sonar(SmallGeometry());
  ElevationSolution solution = SmallSolution();
  SolveSummary summary;
  std::string error;
  ASSERT_TRUE(WriteSolveOutputs(Path(""), "plain", sonar, Image(8, 4, 0.5f),
                                solution, summary, nullptr,
                                ElevationSolverOptions(), &error))
      << error;
  EXPECT_FALSE(std::filesystem::exists(Path("plain.motion.png")));
  for (int s = 0; s < 2; ++s) {
    solution.source_from_target.push_back(Rigid3d());
    MotionVector correction;
    correction << 0.001, -0.002, 0.0, 0.004, 0.0, -0.001;
    solution.motion_correction.push_back(correction);
    SourceMotionPosterior posterior;
    posterior.prior_sigma << 0.005, 0.005, 0.005, 0.005, 0.005, 0.005;
    posterior.posterior_sigma = 0.5 * posterior.prior_sigma;
    posterior.sigma_given_elevation = 0.25 * posterior.prior_sigma;
    posterior.correlation_with_elevation.setConstant(0.5);
    solution.motion_posterior.push_back(posterior);
  }
  const std::vector<MotionVector> truth(2, MotionVector::Constant(0.002));
  ASSERT_TRUE(WriteSolveOutputs(Path(""), "refined", sonar, Image(8, 4, 0.5f),
                                solution, summary, nullptr,
                                ElevationSolverOptions(), &error, &truth))
      << error;
  const std::string picture = ReadText(Path("refined.motion.png"));
  ASSERT_GT(picture.size(), 8u);
  EXPECT_EQ(picture.substr(1, 3), "PNG");
  // Solved again into the folder without refine_motion: the picture of the
  // earlier solve's corrections stayed beside a map that has none.
  ASSERT_TRUE(WriteSolveOutputs(Path(""), "refined", sonar, Image(8, 4, 0.5f),
                                SmallSolution(), summary, nullptr,
                                ElevationSolverOptions(), &error))
      << error;
  EXPECT_FALSE(std::filesystem::exists(Path("refined.motion.png")));
}

// A key that later solvers record, absent from an older report's options,
// is what the solver did before the key: no beam-pattern term (the key came
// with the term, 9225072, and the term is on by default since d545475) and
// no reweighted steps (ff3a537), no speckle smoothing. Read as today's
// defaults, diagnose
// --solution linearized a beam term the map was never solved with.
TEST_F(SolveOutputsTest, AKeyAnOlderReportLacksIsTheSolverBeforeIt) {
  const std::string path = Path("older.report.json");
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(
      path,
      "{\"options\": {\"beta\": 0.4, \"photometric_model\": true, "
      "\"gain_field\": {\"range_nodes\": 4}}}",
      &error));
  ElevationSolverOptions read;
  ASSERT_TRUE(read.gain_field.beam_pattern && read.reweighted_steps &&
              read.speckle_smoothing_px > 0.0 &&
              read.sweep.cost == SweepCost::kZncc &&
              read.gain_field.beam_regressor_smoothing_px > 0.0);
  bool found = false;
  ASSERT_TRUE(ReadSolveReportOptions(path, &read, &found, &error)) << error;
  EXPECT_TRUE(found);
  EXPECT_EQ(read.beta, 0.4);
  EXPECT_FALSE(read.gain_field.beam_pattern);
  EXPECT_FALSE(read.reweighted_steps);
  EXPECT_EQ(read.speckle_smoothing_px, 0.0);
  EXPECT_EQ(read.sweep.cost, SweepCost::kL1);
  EXPECT_EQ(read.finer_level_rounds, 1);
  EXPECT_EQ(read.gain_field.beam_regressor_smoothing_px, 0.0);
}

}  // namespace
}  // namespace fls3d
