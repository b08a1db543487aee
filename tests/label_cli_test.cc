// End-to-end: `fls3d label` as a user runs it. The kill-and-resume test
// interrupts a run with SIGKILL part-way, resumes it, and checks that every
// frame is in manifest.csv exactly once, with valid files, and that frames
// finished before the kill were not redone.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "io/frames_csv.h"
#include "io/npy_file.h"
#include "io/png_image.h"
#include "label/label_manifest.h"
#include "label/label_outputs.h"
#include "test_support/label_test_util.h"
#include "tests/cli_runner.h"

namespace fls3d {
namespace {

namespace fs = std::filesystem;

// Starts `fls3d args...` without a shell; returns its pid.
pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    const std::string binary = Fls3dBinary();
    argv.push_back(const_cast<char*>(binary.c_str()));
    for (const std::string& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_RDWR);
    ::dup2(null, 0);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

std::vector<std::string> DoneFrames(const std::string& out) {
  std::vector<std::string> frames;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 5 && name[0] != '.' &&
        name.compare(name.size() - 5, 5, ".done") == 0) {
      frames.push_back(name.substr(0, name.size() - 5));
    }
  }
  return frames;
}

TEST(LabelCliTest, KilledPartWayAndResumedLosesAndRedoesNothing) {
  const std::string dir = MakeTempDir("label_kill");
  const std::string seq = MakeSampleCopies(dir + "/seq", 8);  // 16 triplets
  const std::string out = dir + "/out";
  const pid_t pid =
      Spawn({"label", "--dataset", seq, "--output", out, "--threads", "2"});
  ASSERT_GT(pid, 0);
  // Kill it as soon as the first frame is recorded.
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (DoneFrames(out).empty() &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";

  // What the killed run finished, and when its files were written.
  std::map<std::string, fs::file_time_type> finished;
  for (const std::string& frame : DoneFrames(out)) {
    LabelRecord record;
    std::string error;
    ASSERT_TRUE(ReadCompletionRecord(out, frame, &record, &error)) << error;
    ASSERT_TRUE(IsFinished(out, record)) << frame;
    finished[frame] = fs::last_write_time(out + "/" + record.elevation);
  }
  ASSERT_FALSE(finished.empty());
  ASSERT_LT(finished.size(), 16u);

  const CliResult r = RunFls3d("label --dataset " + seq + " --output " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(finished.size()) +
                       " finished by an earlier run"),
            std::string::npos)
      << r.out;
  std::vector<LabelRecord> rows;
  std::string error;
  ASSERT_TRUE(ReadLabelManifest(out + "/manifest.csv", &rows, &error)) << error;
  ASSERT_EQ(rows.size(), 16u);
  std::set<std::string> frames;
  for (size_t i = 0; i < rows.size(); ++i) {
    const LabelRecord& row = rows[i];
    EXPECT_EQ(row.index, static_cast<int>(i));
    EXPECT_TRUE(frames.insert(row.frame).second) << row.frame << " twice";
    // c<k>_000000 are w_x triplets, c<k>_000001 t_x (degenerate) ones.
    const bool roll = i % 2 == 0;
    EXPECT_EQ(row.status, roll ? kLabelOk : kLabelDegenerate)
        << row.frame << ": " << row.error;
    Image elevation, mask_values;
    Mask mask;
    EXPECT_TRUE(
        ReadNpyFloat32(out + "/" + row.elevation, 128, 32, &elevation, &error))
        << error;
    EXPECT_TRUE(
        ReadNpyFloat32(out + "/" + row.mask_npy, 128, 32, &mask_values, &error))
        << error;
    EXPECT_TRUE(ReadPngMask(out + "/" + row.mask, 128, 32, &mask, &error))
        << error;
    EXPECT_TRUE(fs::is_regular_file(out + "/" + row.report));
    EXPECT_TRUE(fs::is_regular_file(out + "/" + row.image)) << row.image;
    Image sigma;
    EXPECT_TRUE(ReadNpyFloat32(out + "/" + row.sigma, 128, 32, &sigma, &error))
        << error;
    EXPECT_EQ(row.num_training_pixels > 0, roll) << row.frame;
    const auto it = finished.find(row.frame);
    if (it != finished.end()) {
      EXPECT_EQ(fs::last_write_time(out + "/" + row.elevation), it->second)
          << row.frame << " was labelled again";
    }
  }
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos)
        << e.path();
  }
  fs::remove_all(dir);
}

// The soak (issue 21): `label` over 100 frames at 128x32, SIGKILLed at 20
// random moments (seeded, so that a failure repeats) and restarted each
// time, must end byte-identical to one uninterrupted run: every label
// (.npy, .png), every completion record and the manifest. The reports and
// diagnoses hold timings, so only their presence is compared.
class LabelSoakTest : public ::testing::Test {
 protected:
  static constexpr int kCopies = 50;  // 100 triplets
  static constexpr int kKills = 20;

  void SetUp() override { dir_ = MakeTempDir("label_soak"); }
  void TearDown() override { fs::remove_all(dir_); }

  // An uninterrupted run; returns its duration [s].
  double Reference(const std::string& seq, const std::string& out) {
    const auto start = std::chrono::steady_clock::now();
    const CliResult r = RunFls3d("label --dataset " + seq + " --output " + out +
                                 " --threads 2");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         start)
        .count();
  }

  // One run on `seq`, killed after a random delay in [0, 2 * mean_s].
  // False when it finished before the kill.
  bool KilledRun(const std::string& seq, const std::string& out, double mean_s,
                 std::mt19937* random) {
    const pid_t pid =
        Spawn({"label", "--dataset", seq, "--output", out, "--threads", "2"});
    EXPECT_GT(pid, 0);
    std::uniform_real_distribution<double> delay_s(0.0, 2.0 * mean_s);
    std::this_thread::sleep_for(
        std::chrono::duration<double>(delay_s(*random)));
    ::kill(pid, SIGKILL);
    int status = 0;
    EXPECT_EQ(::waitpid(pid, &status, 0), pid);
    return WIFSIGNALED(status);
  }

  // Everything but timings equal, and no temporaries left.
  void ExpectSameLabels(const std::string& reference, const std::string& out) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(out)) {
      const std::string name = e.path().filename().string();
      EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
      names.insert(name);
    }
    int compared = 0;
    for (const auto& e : fs::directory_iterator(reference)) {
      const std::string name = e.path().filename().string();
      EXPECT_TRUE(names.count(name)) << name << " is missing";
      const std::string ext = e.path().extension().string();
      if (ext == ".npy" || ext == ".png" || ext == ".done" ||
          name == "manifest.csv") {
        EXPECT_EQ(ReadWholeFile(out + "/" + name),
                  ReadWholeFile(reference + "/" + name))
            << name;
        ++compared;
      }
    }
    EXPECT_EQ(compared, 2 * kCopies * 5 + 1);  // 4 labels + record, manifest
  }

  std::string dir_;
};

TEST_F(LabelSoakTest, TwentyKillsEndByteIdenticalToOneRun) {
  const std::string seq = MakeSampleCopies(dir_ + "/seq", kCopies);
  const double seconds = Reference(seq, dir_ + "/reference");
  const std::string out = dir_ + "/out";
  std::mt19937 random(21);
  int kills = 0;
  // The 20 runs together get about half the work's time, so that every
  // kill lands before the work is done.
  while (kills < kKills &&
         KilledRun(seq, out, seconds / (2 * kKills), &random)) {
    ++kills;
  }
  EXPECT_EQ(kills, kKills) << "the runs finished before all kills";
  const CliResult last =
      RunFls3d("label --dataset " + seq + " --output " + out + " --threads 2");
  ASSERT_EQ(last.exit_code, 0) << last.err;
  ExpectSameLabels(dir_ + "/reference", out);
}

// Case 1 under kills: the first half of the killed runs label the dataset
// as it was, the rest after its source poses moved (frames.csv replaced in
// place; another folder would be refused); the end must be the labels of
// the moved poses, as one uninterrupted run writes them.
TEST_F(LabelSoakTest, KillsAcrossAChangedDatasetEndWithTheNewLabels) {
  const std::string seq = MakeSampleCopies(dir_ + "/seq", kCopies);
  const std::string frames_a = ReadWholeFile(seq + "/frames.csv");
  std::vector<FramePose> frames;
  std::string error;
  ASSERT_TRUE(ReadFramesCsv(seq + "/frames.csv", &frames, &error)) << error;
  for (FramePose& f : frames) {
    if (f.name.find("_prev") != std::string::npos) {
      f.world_from_sonar.translation.x() += 0.02;
    }
  }
  ASSERT_TRUE(WriteFramesCsv(seq + "/frames.csv", frames, &error)) << error;
  const std::string frames_b = ReadWholeFile(seq + "/frames.csv");
  const double seconds = Reference(seq, dir_ + "/reference_b");
  std::ofstream(seq + "/frames.csv", std::ios::binary) << frames_a;
  const std::string out = dir_ + "/out";
  std::mt19937 random(1021);
  for (int kill = 0; kill < kKills; ++kill) {
    if (kill == kKills / 2) {
      std::ofstream(seq + "/frames.csv", std::ios::binary) << frames_b;
    }
    if (!KilledRun(seq, out, seconds / (2 * kKills), &random)) break;
  }
  std::ofstream(seq + "/frames.csv", std::ios::binary) << frames_b;
  const CliResult last =
      RunFls3d("label --dataset " + seq + " --output " + out + " --threads 2");
  ASSERT_EQ(last.exit_code, 0) << last.err;
  ExpectSameLabels(dir_ + "/reference_b", out);
}

TEST(LabelCliTest, BadFlagsAreOneLineErrorsWithoutOutput) {
  const std::string dir = MakeTempDir("label_bad");
  const std::string sample = std::string(FLS3D_SOURCE_DIR) + "/datasets/sample";
  const std::string out = dir + "/out";
  const std::pair<std::string, std::string> cases[] = {
      {"--shard 3/2", "flag --shard = '3/2': shard index 3 must be in [0, 2)"},
      {"--shard 1", "flag --shard = '1' is not of the form i/N"},
      {"--threads -1", "flag --threads = -1 must be in [0, "},
      {"--beta 2", "flag --beta"},
      {"--frame nope", "no triplet has target frame 'nope'"},
      {"--sweep_hypotheses 0", "sweep"},
      {"--degenerate_below 2", "flag --degenerate_below"},
      {"--posterior=false", "do not apply to label"},
      {"--solution x", "do not apply to label"},
  };
  for (const auto& [args, expected] : cases) {
    const CliResult r =
        RunFls3d("label --dataset " + sample + " --output " + out + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("fls3d label: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  const CliResult missing =
      RunFls3d("label --dataset " + dir + "/missing --output " + out);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find(dir + "/missing"), std::string::npos)
      << missing.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(LabelCliTest, AFailedFrameGivesExitCodeOneAndAManifestRow) {
  const std::string dir = MakeTempDir("label_fail");
  const std::string seq = MakeSampleCopies(dir + "/seq", 1);
  {
    std::ofstream f(seq + "/images/c0_000000_prev.png", std::ios::binary);
    f << "not a png";
  }
  const CliResult r =
      RunFls3d("label --dataset " + seq + " --output " + dir + "/out");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("fls3d label: error: frame c0_000000: "),
            std::string::npos)
      << r.err;
  std::vector<LabelRecord> rows;
  std::string error;
  ASSERT_TRUE(ReadLabelManifest(dir + "/out/manifest.csv", &rows, &error));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].status, kLabelFailed);
  EXPECT_NE(rows[0].error.find("c0_000000_prev.png"), std::string::npos);
  EXPECT_EQ(rows[1].status, kLabelDegenerate);
  fs::remove_all(dir);
}

// Issue 16: with --refine_motion the labels belong to the refined motions.
// The label's diagnosis holds them fixed, as `diagnose --refine_motion`
// does; it linearized at the navigation's motions before (observable
// fraction 0.093 against diagnose's 0.075 on the sample's first frame).
TEST(LabelCliTest, RefineMotionDiagnosesAtTheRefinedMotions) {
  const std::string dir = MakeTempDir("label_motion");
  const std::string sample = std::string(FLS3D_SOURCE_DIR) + "/datasets/sample";
  const CliResult labelled =
      RunFls3d("label --dataset " + sample + " --output " + dir +
               "/label --refine_motion");
  ASSERT_EQ(labelled.exit_code, 0) << labelled.err;
  const CliResult diagnosed =
      RunFls3d("diagnose --dataset " + sample + " --frame 000000 --output " +
               dir + "/diagnose --refine_motion");
  ASSERT_EQ(diagnosed.exit_code, 0) << diagnosed.err;
  const nlohmann::json label = nlohmann::json::parse(
      ReadWholeFile(dir + "/label/000000.diagnosis.json"));
  const nlohmann::json diagnose = nlohmann::json::parse(
      ReadWholeFile(dir + "/diagnose/000000.diagnosis.json"));
  // Threads differ (label solves each frame on one), so within rounding.
  const double fraction = diagnose["observable_fraction"].get<double>();
  EXPECT_GT(fraction, 0.0);
  EXPECT_NEAR(label["observable_fraction"].get<double>(), fraction, 1e-6);
  const double sigma =
      diagnose["at_solution"]["median_sigma_rad"].get<double>();
  EXPECT_NEAR(label["at_solution"]["median_sigma_rad"].get<double>(), sigma,
              1e-6 * sigma);
  fs::remove_all(dir);
}

// With CHOLMOD the command restarts itself with OMP_THREAD_LIMIT=1
// (label/openmp_limit.h); the restarted run must see the same arguments.
TEST(LabelCliTest, TheCholmodRestartKeepsTheArguments) {
  const std::string dir = MakeTempDir("label_cholmod");
  const std::string seq = MakeSampleCopies(dir + "/seq", 1);
  const CliResult r = RunFls3d("label --dataset " + seq + " --output " + dir +
                               "/out --frame c0_000000 --threads 1 "
                               "--linear_solver sparse_normal_cholesky");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("labelled 1 frames"), std::string::npos) << r.out;
  std::vector<LabelRecord> rows;
  std::string error;
  ASSERT_TRUE(ReadLabelManifest(dir + "/out/manifest.csv", &rows, &error));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].status, kLabelOk);
  fs::remove_all(dir);
}

std::string FileText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(LabelCliTest, ShardsAndTheirMerge) {
  const std::string dir = MakeTempDir("label_shards");
  const std::string seq = MakeSampleCopies(dir + "/seq", 1);
  const CliResult first = RunFls3d("label --dataset " + seq + " --output " +
                                   dir + "/shard_0 --shard 0/2 --threads 1");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.out.find("labelled 1 frames"), std::string::npos)
      << first.out;
  // Shard 1 as Slurm runs it when task 1 alone is resubmitted
  // (sbatch --array=1): the array no longer says how many shards there are.
  const std::string script = "FLS3D=" + Fls3dBinary() + " bash " +
                             FLS3D_SOURCE_DIR + "/scripts/label_slurm.sh " +
                             seq + " " + dir + " >" + dir + "/task.log 2>&1";
  const std::string resubmitted =
      "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=1 SLURM_ARRAY_TASK_MIN=1 "
      "SLURM_ARRAY_TASK_MAX=1 SLURM_CPUS_PER_TASK=1 ";
  // It used to label everything into shard_0 as shard 0/1.
  EXPECT_NE(std::system((resubmitted + script).c_str()), 0);
  EXPECT_NE(FileText(dir + "/task.log").find("set FLS3D_SHARDS"),
            std::string::npos)
      << FileText(dir + "/task.log");
  EXPECT_FALSE(fs::exists(dir + "/shard_1"));
  ASSERT_EQ(std::system((resubmitted + "FLS3D_SHARDS=2 " + script).c_str()), 0)
      << FileText(dir + "/task.log");
  const CliResult bad =
      RunFls3d("label --merge " + dir + "/shard_0 --output " + dir + "/merged");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("shard 1/2 is missing"), std::string::npos) << bad.err;
  // Issue 21, case 3: the output may not be one of the shards.
  const std::string manifest_0 = ReadWholeFile(dir + "/shard_0/manifest.csv");
  const CliResult into_shard =
      RunFls3d("label --merge " + dir + "/shard_0," + dir +
               "/shard_1 --output " + dir + "/shard_0");
  EXPECT_EQ(into_shard.exit_code, 2);
  EXPECT_NE(into_shard.err.find("is shard folder"), std::string::npos)
      << into_shard.err;
  EXPECT_EQ(ReadWholeFile(dir + "/shard_0/manifest.csv"), manifest_0);
  const CliResult r = RunFls3d("label --merge " + dir + "/shard_0," + dir +
                               "/shard_1 --output " + dir + "/merged");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<LabelRecord> rows;
  std::string error;
  ASSERT_TRUE(ReadLabelManifest(dir + "/merged/manifest.csv", &rows, &error));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].frame, "c0_000000");
  EXPECT_EQ(rows[0].elevation, "../shard_0/c0_000000.elevation.npy");
  EXPECT_EQ(rows[1].elevation, "../shard_1/c0_000001.elevation.npy");
  fs::remove_all(dir);
}

// Shards labelled with other solver or diagnosis options hold labels of
// different maps; merged, one manifest mixed them (a shard resubmitted with
// --refine_motion --beta 0.9 merged silently with a default one).
TEST(LabelCliTest, MergeRefusesShardsLabelledWithOtherOptions) {
  const std::string dir = MakeTempDir("label_shard_options");
  const std::string seq = MakeSampleCopies(dir + "/seq", 1);
  const std::string label = "label --dataset " + seq + " --threads 1 --output ";
  ASSERT_EQ(RunFls3d(label + dir + "/shard_0 --shard 0/2").exit_code, 0);
  ASSERT_EQ(RunFls3d(label + dir + "/shard_1 --shard 1/2 --beta 0.5").exit_code,
            0);
  const std::string merge =
      "label --merge " + dir + "/shard_0," + dir + "/shard_1 --output " + dir;
  const CliResult bad = RunFls3d(merge + "/merged");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("shard_1/label_run.json: field 'options' has "
                         "beta=0.5, but " +
                         dir + "/shard_0 labelled with beta=0.3"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(dir + "/merged/manifest.csv"));
  // Relabelled with the same options, the shards merge.
  ASSERT_EQ(RunFls3d(label + dir + "/shard_1 --shard 1/2").exit_code, 0);
  const CliResult r = RunFls3d(merge + "/merged");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fls3d
