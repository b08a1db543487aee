// End-to-end: `fls3d motion-field` reproduces the paper's Fig. 4 and rejects
// bad input with a one-line error and no output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "tests/cli_runner.h"

namespace fls3d {
namespace {

struct Row {
  double theta_deg, dx_exact, dy_exact, dx_approx, dy_approx;
};

std::vector<Row> ParseCsv(const std::string& text) {
  std::vector<Row> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    Row r;
    char c;
    std::istringstream s(line);
    s >> r.theta_deg >> c >> r.dx_exact >> c >> r.dy_exact >> c >>
        r.dx_approx >> c >> r.dy_approx;
    if (s) rows.push_back(r);
  }
  return rows;
}

TEST(MotionFieldCliTest, ReproducesFigure4a) {
  const std::string dir = MakeTempDir("mf");
  const CliResult r = RunFls3d(
      "motion-field --range_m 3.5 --elevation_deg 3.5 --wx 10 --output " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<Row> rows = ParseCsv(r.out);
  ASSERT_EQ(rows.size(), 61u);  // -15..15 step 0.5
  const double k = 3.5 * (10 * M_PI / 180) * std::tan(3.5 * M_PI / 180);
  for (const Row& row : rows) {
    const double t = row.theta_deg * M_PI / 180;
    EXPECT_NEAR(row.dy_exact, -k * std::cos(t) * std::cos(t), 1e-8);
    EXPECT_NEAR(row.dx_exact, k * std::cos(t) * std::sin(t), 1e-8);
  }
  EXPECT_NEAR(rows[30].theta_deg, 0.0, 1e-12);
  EXPECT_NEAR(rows[30].dy_exact, -0.0374, 5e-5);
  // ρ and γ of the default sensor: 3 mm, and 3.5 m × 30°/128.
  EXPECT_NE(r.out.find("rho = 0.003 m"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gamma = r * dtheta = 0.0143"), std::string::npos);
  // The same CSV is in the output folder, beside the plot.
  EXPECT_EQ(ReadWholeFile(dir + "/motion_field.csv"), r.out);
  EXPECT_GT(std::filesystem::file_size(dir + "/motion_field.png"), 1000u);
  std::filesystem::remove_all(dir);
}

TEST(MotionFieldCliTest, ReproducesFigure4bAnd4c) {
  const CliResult wy = RunFls3d("motion-field --wy 10");
  ASSERT_EQ(wy.exit_code, 0) << wy.err;
  const CliResult tz = RunFls3d("motion-field --tz 0.1745");
  ASSERT_EQ(tz.exit_code, 0) << tz.err;
  const double phi = 3.5 * M_PI / 180;
  const double k = 3.5 * (10 * M_PI / 180) * std::tan(phi);
  for (const Row& row : ParseCsv(wy.out)) {
    const double t = row.theta_deg * M_PI / 180;
    EXPECT_NEAR(row.dx_exact, k * std::sin(t) * std::sin(t), 1e-8);
  }
  for (const Row& row : ParseCsv(tz.out)) {
    const double t = row.theta_deg * M_PI / 180;
    EXPECT_NEAR(row.dx_exact, -0.1745 * std::sin(phi) * std::cos(t), 1e-8);
  }
}

TEST(MotionFieldCliTest, BadInputIsAOneLineErrorWithoutOutput) {
  const std::string dir = MakeTempDir("mf_bad");
  const std::string out = dir + "/out";
  for (const std::string& args :
       {std::string("--range_m -1"), std::string("--azimuth_step_deg 0"),
        std::string("--sonar ") + dir + "/missing.json",
        std::string("--dataset somewhere"), std::string("--wx nan"),
        // Issue 21, case 14: finite, but the field overflowed to -inf.
        std::string("--wx 1e308"), std::string("--tz -1e300"),
        std::string("--range_m 1e300")}) {
    const CliResult r = RunFls3d("motion-field " + args + " --output " + out);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out + "/motion_field.csv")) << args;
  }
  std::filesystem::remove_all(dir);
}

// Issue 21, case 4: on a full disk the CSV was left without its plot. Files
// cannot grow past the CSV's size here (ulimit -f, SIGXFSZ ignored), so the
// plot fails, and the CSV must not appear either.
TEST(MotionFieldCliTest, AFullDiskWritesNeitherFile) {
  const std::string dir = MakeTempDir("mf_full");
  const std::string args = "motion-field --range_m 3.5 --wx 10 --output ";
  ASSERT_EQ(RunFls3d(args + dir + "/ok").exit_code, 0);
  const auto csv_bytes =
      std::filesystem::file_size(dir + "/ok/motion_field.csv");
  const auto png_bytes =
      std::filesystem::file_size(dir + "/ok/motion_field.png");
  const auto blocks = csv_bytes / 1024 + 1;  // ulimit -f counts 1024 bytes
  ASSERT_GT(png_bytes, blocks * 1024);
  const std::string command = "bash -c 'trap \"\" XFSZ; ulimit -f " +
                              std::to_string(blocks) + "; exec " +
                              Fls3dBinary() + " " + args + dir +
                              "/full' >/dev/null 2>" + dir + "/err";
  EXPECT_NE(std::system(command.c_str()), 0);
  EXPECT_NE(ReadWholeFile(dir + "/err").find("motion_field.png"),
            std::string::npos);
  EXPECT_TRUE(std::filesystem::is_empty(dir + "/full"));
  std::filesystem::remove_all(dir);
}

// --verdict: Section III's verdicts for the basic motions at Table I's
// magnitudes, verdict.json and the heat map.
TEST(MotionFieldCliTest, VerdictMatchesSectionIII) {
  const std::string dir = MakeTempDir("mf_verdict");
  const CliResult wx =
      RunFls3d("motion-field --verdict --wx 5 --output " + dir);
  ASSERT_EQ(wx.exit_code, 0) << wx.err;
  EXPECT_EQ(wx.out.rfind("verdict: effective (dominant component wx)\n", 0), 0u)
      << wx.out;
  const nlohmann::json j =
      nlohmann::json::parse(ReadWholeFile(dir + "/verdict.json"));
  EXPECT_EQ(j["verdict"], "effective");
  EXPECT_EQ(j["dominant_component"], "wx");
  EXPECT_NEAR(j["motion"]["wx_deg"].get<double>(), 5.0, 1e-12);
  // Eq. 12: ω_x cosθ / (Δθ cos²φ) beams per rad, × the 14° aperture.
  EXPECT_NEAR(j["aperture_displacement_px"]["max"].get<double>(), 5.24, 0.01);
  EXPECT_EQ(j["components"]["tx"]["verdict"], "degenerate");
  EXPECT_GT(std::filesystem::file_size(dir + "/motion_sensitivity.png"), 1000u);
  EXPECT_FALSE(std::filesystem::exists(dir + "/motion_field.csv"));

  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--tx 0.12", "degenerate"}, {"--ty -0.08", "degenerate"},
      {"--wz 10", "degenerate"},   {"--wy 3", "weak"},
      {"--tz 0.08", "effective"},  {"--wx -10", "effective"}};
  for (const auto& [motion, verdict] : cases) {
    const CliResult r = RunFls3d("motion-field --verdict " + motion);
    ASSERT_EQ(r.exit_code, 0) << motion << ": " << r.err;
    EXPECT_EQ(r.out.rfind("verdict: " + verdict, 0), 0u) << motion << r.out;
  }
  std::filesystem::remove_all(dir);
}

TEST(MotionFieldCliTest, VerdictBadInputWritesNothing) {
  const std::string dir = MakeTempDir("mf_verdict_bad");
  const std::string out = dir + "/out";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--wy inf", "--wy"},
      {"--sonar " + dir + "/none.json", "none.json"},
      {"--tz 0.1 --frame x", "--frame"}};
  for (const auto& [args, named] : cases) {
    const CliResult r =
        RunFls3d("motion-field --verdict " + args + " --output " + out);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out + "/verdict.json")) << args;
  }
  std::filesystem::remove_all(dir);
}

TEST(CliTest, HelpListsCommandsAndUnknownCommandsFail) {
  const CliResult help = RunFls3d("help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("motion-field"), std::string::npos);
  const CliResult command_help = RunFls3d("motion-field --help");
  EXPECT_EQ(command_help.exit_code, 0);
  EXPECT_NE(command_help.out.find("--wx"), std::string::npos);
  EXPECT_EQ(command_help.out.find("--dataset"), std::string::npos);
  const CliResult unknown = RunFls3d("no-such-command");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("no-such-command"), std::string::npos);
}

}  // namespace
}  // namespace fls3d
