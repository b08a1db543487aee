#include "label/label_run.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "io/frames_csv.h"
#include "label/label_merge.h"
#include "label/label_outputs.h"
#include "test_support/label_test_util.h"
#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

namespace fs = std::filesystem;

class LabelRunTest : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    seq_ = MakeSampleCopies(Path("seq"), 2);  // 4 triplets
  }

  LabelRunSummary Run(const std::string& out, int workers,
                      const std::string& shard = "") {
    LabelRunOptions options;
    options.num_workers = workers;
    std::string error;
    EXPECT_TRUE(ParseShard(shard, &options.shard, &error)) << error;
    LabelRunSummary summary;
    EXPECT_TRUE(RunLabelling(options, seq_, out, &summary, &error)) << error;
    return summary;
  }

  std::string seq_;
};

TEST_F(LabelRunTest, LabelsAreTheSameForAnyWorkerCount) {
  const LabelRunSummary one = Run(Path("one"), 1);
  const LabelRunSummary two = Run(Path("two"), 2);
  EXPECT_EQ(one.num_frames, 4);
  EXPECT_EQ(one.num_labelled, 4);
  EXPECT_EQ(one.num_failed, 0);
  EXPECT_EQ(two.num_labelled, 4);
  const std::string manifest = ReadText(Path("one/manifest.csv"));
  EXPECT_EQ(manifest, ReadText(Path("two/manifest.csv")));
  std::vector<LabelRecord> rows;
  std::string error;
  ASSERT_TRUE(ParseLabelManifest(manifest, "m", &rows, &error)) << error;
  ASSERT_EQ(rows.size(), 4u);
  const char* names[] = {"c0_000000", "c0_000001", "c1_000000", "c1_000001"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(rows[i].index, i);
    EXPECT_EQ(rows[i].frame, names[i]);
    // *_000000 is the sample's w_x triplet, *_000001 its t_x one.
    EXPECT_EQ(rows[i].status, i % 2 == 0 ? kLabelOk : kLabelDegenerate);
    for (const std::string& file :
         {rows[i].elevation, rows[i].sigma, rows[i].mask, rows[i].mask_npy}) {
      EXPECT_EQ(ReadText(Path("one/" + file)), ReadText(Path("two/" + file)))
          << file;
    }
  }
  LabelRunInfo info;
  ASSERT_TRUE(ReadLabelRunInfo(Path("one"), &info, &error)) << error;
  EXPECT_EQ(info.dataset, fs::canonical(seq_).string());
  EXPECT_EQ(info.num_frames, 4);
  EXPECT_EQ(info.num_finished, 4);
}

TEST_F(LabelRunTest, ResumingRedoesOnlyWhatIsNotFinished) {
  const std::string out = Path("out");
  Run(out, 2, "0/2");  // frames 0 and 2
  const fs::file_time_type first =
      fs::last_write_time(out + "/c0_000000.elevation.npy");
  // Frame 2 lost a file; a killed writer left a temporary behind.
  fs::remove(out + "/c1_000000.mask.png");
  WriteText("out/.c0_000001.elevation.npy.tmp.99999.0", "partial");
  const LabelRunSummary summary = Run(out, 2);
  EXPECT_EQ(summary.num_resumed, 1);
  EXPECT_EQ(summary.num_labelled, 3);
  EXPECT_EQ(summary.num_degenerate, 2);  // c0_000001 and c1_000001 (t_x)
  EXPECT_EQ(fs::last_write_time(out + "/c0_000000.elevation.npy"), first);
  EXPECT_TRUE(fs::exists(out + "/c1_000000.mask.png"));
  EXPECT_FALSE(fs::exists(out + "/.c0_000001.elevation.npy.tmp.99999.0"));
  std::vector<LabelRecord> rows;
  std::string error;
  ASSERT_TRUE(ReadLabelManifest(out + "/manifest.csv", &rows, &error));
  ASSERT_EQ(rows.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rows[i].index, i);
  // A third run has nothing left to do, and labels no degenerate frame
  // (the summary line counts this run's frames, not the resumed).
  const LabelRunSummary third = Run(out, 2);
  EXPECT_EQ(third.num_resumed, 4);
  EXPECT_EQ(third.num_labelled, 0);
  EXPECT_EQ(third.num_degenerate, 0);
  // Relabelling one frame keeps the others in the manifest.
  fs::remove(out + "/c0_000001.done");
  LabelRunOptions options;
  options.frame_name = "c0_000001";
  LabelRunSummary one;
  ASSERT_TRUE(RunLabelling(options, seq_, out, &one, &error)) << error;
  EXPECT_EQ(one.num_frames, 1);
  EXPECT_EQ(one.num_labelled, 1);
  ASSERT_TRUE(ReadLabelManifest(out + "/manifest.csv", &rows, &error));
  EXPECT_EQ(rows.size(), 4u);
  LabelRunInfo info;
  ASSERT_TRUE(ReadLabelRunInfo(out, &info, &error)) << error;
  EXPECT_EQ(info.num_frames, 4);
  EXPECT_EQ(info.num_finished, 4);
}

// Issue 21, case 1: a resume on the dataset with other source poses must
// not keep the labels of the first poses. (Another dataset folder is
// refused as a whole: RefusesAFolderOfAnotherSequence.)
TEST_F(LabelRunTest, ResumingOnChangedInputsLabelsAgain) {
  const std::string out = Path("out");
  Run(out, 2);
  const std::string before = ReadText(out + "/c1_000000.elevation.npy");
  // The same frames, but c1's source poses moved by 5 cm.
  const std::string changed = seq_;
  std::vector<FramePose> frames;
  std::string error;
  ASSERT_TRUE(ReadFramesCsv(changed + "/frames.csv", &frames, &error));
  for (FramePose& f : frames) {
    if (f.name.rfind("c1_", 0) == 0 && f.name.find("_prev") != f.name.npos) {
      f.world_from_sonar.translation.x() += 0.05;
    }
  }
  ASSERT_TRUE(WriteFramesCsv(changed + "/frames.csv", frames, &error));
  LabelRunOptions options;
  LabelRunSummary summary;
  ASSERT_TRUE(RunLabelling(options, changed, out, &summary, &error)) << error;
  EXPECT_EQ(summary.num_resumed, 2);  // c0's frames: same inputs
  EXPECT_EQ(summary.num_changed, 2);
  EXPECT_EQ(summary.num_labelled, 2);
  // Every label is the one a fresh run on the changed dataset writes.
  ASSERT_TRUE(RunLabelling(options, changed, Path("fresh"), &summary, &error));
  for (const char* name : {"c1_000000", "c1_000001", "c0_000000"}) {
    for (const char* suffix : {".elevation.npy", ".sigma.npy", ".mask.npy"}) {
      const std::string file = std::string(name) + suffix;
      EXPECT_EQ(ReadText(out + "/" + file), ReadText(Path("fresh/" + file)))
          << file;
    }
  }
  EXPECT_NE(ReadText(out + "/c1_000000.elevation.npy"), before);
  // Other options relabel everything.
  options.frame.solver.lambda_s = 2.0;
  ASSERT_TRUE(RunLabelling(options, changed, out, &summary, &error)) << error;
  EXPECT_EQ(summary.num_resumed, 0);
  EXPECT_EQ(summary.num_changed, 4);
  // A record without a fingerprint (an older run) is not trusted either.
  std::string record = ReadText(out + "/c0_000000.done");
  const size_t at = record.find("\"inputs\"");
  ASSERT_NE(at, std::string::npos);
  record = record.substr(0, record.rfind(',', at)) + "\n}\n";
  WriteText("out/c0_000000.done", record);
  ASSERT_TRUE(RunLabelling(options, changed, out, &summary, &error)) << error;
  EXPECT_EQ(summary.num_resumed, 3);
  EXPECT_EQ(summary.num_changed, 1);
}

// Issue 21, case 2: the manifest's image paths are relative to where the
// output folder is now, not where it was when the frame was labelled.
TEST_F(LabelRunTest, ResumedRowsPointAtTheDatasetFromHere) {
  Run(Path("out"), 2, "0/2");
  fs::create_directories(Path("deeper"));
  fs::rename(Path("out"), Path("deeper/out"));
  const std::string out = Path("deeper/out");
  LabelRunOptions options;
  LabelRunSummary summary;
  std::string error;
  ASSERT_TRUE(RunLabelling(options, seq_, out, &summary, &error)) << error;
  EXPECT_EQ(summary.num_resumed, 2);  // same bytes: nothing to redo
  EXPECT_EQ(summary.num_changed, 0);
  std::vector<LabelRecord> rows;
  ASSERT_TRUE(ReadLabelManifest(out + "/manifest.csv", &rows, &error));
  ASSERT_EQ(rows.size(), 4u);
  for (const LabelRecord& r : rows) {
    EXPECT_EQ(r.image, "../../seq/images/" + r.frame + ".png");
  }
}

TEST_F(LabelRunTest, ShardsMergeIntoTheManifestOfOneRun) {
  Run(Path("all"), 2);
  Run(Path("s1"), 1, "1/2");
  std::vector<LabelRecord> merged;
  std::string error;
  // Shard 0 is missing so far.
  EXPECT_FALSE(MergeLabelShards({Path("s1")}, Path("merged"), &merged, &error));
  EXPECT_TRUE(Contains(error, "shard 0/2 is missing"));
  Run(Path("s0"), 1, "0/2");
  ASSERT_TRUE(MergeLabelShards({Path("s1"), Path("s0")}, Path("merged"),
                               &merged, &error))
      << error;
  std::vector<LabelRecord> all, read;
  ASSERT_TRUE(ReadLabelManifest(Path("all/manifest.csv"), &all, &error));
  ASSERT_TRUE(ReadLabelManifest(Path("merged/manifest.csv"), &read, &error));
  ASSERT_EQ(read.size(), all.size());
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(read[i].frame, all[i].frame);
    EXPECT_EQ(read[i].final_cost, all[i].final_cost);
    EXPECT_EQ(read[i].image, all[i].image);  // merged/ and all/ are siblings
    const std::string shard = i % 2 == 0 ? "s0" : "s1";
    EXPECT_EQ(read[i].elevation, "../" + shard + "/" + all[i].elevation);
    EXPECT_EQ(ReadText(Path("merged/" + read[i].elevation)),
              ReadText(Path("all/" + all[i].elevation)));
  }
}

// A folder holds one sequence's labels: labelling another sequence into it
// (the simulator's frame names repeat) used to take the frames recorded
// there as finished.
TEST_F(LabelRunTest, RefusesAFolderOfAnotherSequence) {
  Run(Path("out"), 1, "0/2");
  const std::string other = MakeSampleCopies(Path("other"), 2);
  LabelRunOptions options;
  options.num_workers = 1;
  options.shard = Shard{0, 2};
  LabelRunSummary summary;
  std::string error;
  EXPECT_FALSE(RunLabelling(options, other, Path("out"), &summary, &error));
  EXPECT_TRUE(Contains(error, "label_run.json: field 'dataset' is")) << error;
  EXPECT_TRUE(Contains(error, "another sequence")) << error;
  options.shard = Shard{0, 2};
  EXPECT_TRUE(RunLabelling(options, seq_, Path("out"), &summary, &error))
      << error;
  EXPECT_EQ(summary.num_resumed, 2);
}

TEST_F(LabelRunTest, AFailedFrameIsListedAndTheRunGoesOn) {
  WriteText("seq/images/c1_000000.png", "garbage");
  const LabelRunSummary summary = Run(Path("out"), 2);
  EXPECT_EQ(summary.num_failed, 1);
  EXPECT_EQ(summary.num_labelled, 3);
  std::vector<LabelRecord> rows;
  std::string error;
  ASSERT_TRUE(ReadLabelManifest(Path("out/manifest.csv"), &rows, &error));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[2].status, kLabelFailed);
  EXPECT_TRUE(Contains(rows[2].error, "c1_000000.png"));
  EXPECT_EQ(rows[3].status, kLabelDegenerate);
  EXPECT_EQ(summary.num_degenerate, 2);
}

TEST_F(LabelRunTest, RefusesAFolderAnotherRunHolds) {
  fs::create_directories(Path("out"));
  const int fd =
      ::open(Path("out/.label.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  LabelRunOptions options;
  LabelRunSummary summary;
  std::string error;
  EXPECT_FALSE(RunLabelling(options, seq_, Path("out"), &summary, &error));
  EXPECT_TRUE(Contains(error, "another fls3d label run"));
  ::close(fd);
}

TEST_F(LabelRunTest, BadOptionsAndFramesAreErrorsWithoutOutput) {
  LabelRunOptions options;
  LabelRunSummary summary;
  std::string error;
  options.num_workers = -1;
  EXPECT_FALSE(RunLabelling(options, seq_, Path("out"), &summary, &error));
  EXPECT_TRUE(Contains(error, "num_workers = -1"));
  options.num_workers = 0;
  options.frame.solver.beta = 2.0;
  EXPECT_FALSE(RunLabelling(options, seq_, Path("out"), &summary, &error));
  EXPECT_TRUE(Contains(error, "frame.solver.beta"));
  options.frame.solver.beta = 0.3;
  options.frame.diagnosis.effective_from = -1.0;
  EXPECT_FALSE(RunLabelling(options, seq_, Path("out"), &summary, &error));
  EXPECT_TRUE(Contains(error, "frame.diagnosis.effective_from"));
  options.frame.diagnosis.effective_from = 0.25;
  options.frame.solver.beta = 0.3;
  options.frame_name = "nope";
  EXPECT_FALSE(RunLabelling(options, seq_, Path("out"), &summary, &error));
  EXPECT_TRUE(Contains(error, "no triplet has target frame 'nope'"));
  options.frame_name = "c0_000001";
  options.shard = Shard{0, 2};
  EXPECT_FALSE(RunLabelling(options, seq_, Path("out"), &summary, &error));
  EXPECT_TRUE(Contains(error, "'c0_000001' is not in shard 0/2"));
  EXPECT_FALSE(fs::exists(Path("out")));
}

}  // namespace
}  // namespace fls3d
