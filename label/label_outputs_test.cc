#include "label/label_outputs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "io/atomic_file.h"
#include "io/npy_file.h"
#include "io/png_image.h"
#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class LabelOutputsTest : public TempDirTest {};

TEST_F(LabelOutputsTest, WritesTheLabelFilesAndARecordThatReadsBack) {
  Image elevation(3, 4, std::nanf(""));
  elevation(1, 2) = 0.05f;
  Image sigma(3, 4, 0.01f);
  Mask mask(3, 4);
  mask(1, 2) = 1;
  FrameLabelFiles files;
  files.elevation_rad = &elevation;
  files.sigma_rad = &sigma;
  files.training_mask = &mask;
  files.report_json = "{}\n";
  LabelRecord record;
  record.index = 4;
  record.frame = "f";
  record.status = kLabelOk;
  std::string error;
  ASSERT_TRUE(WriteFrameLabels(dir_, "f", files, &record, &error)) << error;
  EXPECT_EQ(record.elevation, "f.elevation.npy");
  EXPECT_EQ(record.sigma, "f.sigma.npy");
  EXPECT_EQ(record.mask, "f.mask.png");
  EXPECT_EQ(record.mask_npy, "f.mask.npy");
  EXPECT_EQ(record.report, "f.report.json");
  Image read;
  ASSERT_TRUE(ReadNpyFloat32(Path("f.elevation.npy"), 3, 4, &read, &error));
  EXPECT_EQ(read(1, 2), 0.05f);
  EXPECT_TRUE(std::isnan(read(0, 0)));
  ASSERT_TRUE(ReadNpyFloat32(Path("f.mask.npy"), 3, 4, &read, &error));
  EXPECT_EQ(read(1, 2), 1.0f);
  EXPECT_EQ(read(0, 0), 0.0f);
  Mask png;
  ASSERT_TRUE(ReadPngMask(Path("f.mask.png"), 3, 4, &png, &error)) << error;
  EXPECT_EQ(png, mask);
  // Not finished before its record exists.
  LabelRecord back;
  EXPECT_FALSE(ReadCompletionRecord(dir_, "f", &back, &error));

  record.observable_fraction = 0.25;
  record.final_cost = 1.5;
  record.num_training_pixels = 1;
  ASSERT_TRUE(WriteCompletionRecord(dir_, record, &error)) << error;
  ASSERT_TRUE(ReadCompletionRecord(dir_, "f", &back, &error)) << error;
  EXPECT_EQ(back.index, 4);
  EXPECT_EQ(back.status, kLabelOk);
  EXPECT_EQ(back.sigma, "f.sigma.npy");
  EXPECT_EQ(back.observable_fraction, 0.25);
  EXPECT_EQ(back.final_cost, 1.5);
  EXPECT_EQ(back.num_training_pixels, 1);
  EXPECT_TRUE(IsFinished(dir_, back));
  // A lost file, or a failed status, means the frame is redone.
  std::filesystem::remove(Path("f.mask.npy"));
  EXPECT_FALSE(IsFinished(dir_, back));
  ASSERT_TRUE(WriteFrameLabels(dir_, "f", files, &record, &error));
  EXPECT_TRUE(IsFinished(dir_, back));
  back.status = kLabelFailed;
  EXPECT_FALSE(IsFinished(dir_, back));
}

TEST_F(LabelOutputsTest, CorruptOrForeignRecordsAreNotFinished) {
  LabelRecord record;
  std::string error;
  WriteText("g.done", "{\"frame\": \"g\"");
  EXPECT_FALSE(ReadCompletionRecord(dir_, "g", &record, &error));
  EXPECT_TRUE(Contains(error, "g.done: not a JSON object"));
  WriteText("h.done", "{\"frame\": \"h\"}");
  EXPECT_FALSE(ReadCompletionRecord(dir_, "h", &record, &error));
  EXPECT_TRUE(Contains(error, "h.done"));
  LabelRecord other;
  other.frame = "k";
  other.status = kLabelOk;
  ASSERT_TRUE(WriteCompletionRecord(dir_, other, &error));
  std::filesystem::rename(Path("k.done"), Path("j.done"));
  EXPECT_FALSE(ReadCompletionRecord(dir_, "j", &record, &error));
  EXPECT_TRUE(Contains(error, "field 'frame' is 'k', expected 'j'"));
}

// Ints of a record that are not ints: an error naming the field, never a
// truncated or undefined conversion (found by fuzz/label_record_fuzzer.cc).
TEST_F(LabelOutputsTest, RecordIntsOutOfRangeAreErrors) {
  LabelRecord record;
  record.index = 0;
  record.frame = "m";
  record.status = kLabelOk;
  std::string error;
  ASSERT_TRUE(WriteCompletionRecord(dir_, record, &error)) << error;
  std::string text;
  ASSERT_TRUE(ReadFileToString(Path("m.done"), &text, &error)) << error;
  const std::string field = "\"index\": 0";
  const size_t at = text.find(field);
  ASSERT_NE(at, std::string::npos) << text;
  for (const char* bad : {"1.1e83", "2.5", "4294967296", "\"7\""}) {
    std::string edited = text;
    edited.replace(at, field.size(), std::string("\"index\": ") + bad);
    WriteText("m.done", edited);
    EXPECT_FALSE(ReadCompletionRecord(dir_, "m", &record, &error)) << bad;
    EXPECT_TRUE(Contains(error, "m.done: field 'index': ")) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
  std::string whole = text;
  whole.replace(at, field.size(), "\"index\": 3.0");
  WriteText("m.done", whole);
  ASSERT_TRUE(ReadCompletionRecord(dir_, "m", &record, &error)) << error;
  EXPECT_EQ(record.index, 3);
}

TEST_F(LabelOutputsTest, RemovesOnlyTheTemporariesOfTheGivenFiles) {
  WriteText(".a.elevation.npy.tmp.123.0", "x");
  WriteText(".a.done.tmp.123.1", "x");
  WriteText(".b.elevation.npy.tmp.123.2", "x");  // not ours
  WriteText("a.elevation.npy", "x");             // a real output
  EXPECT_EQ(RemoveStaleTemporaries(dir_, {"a.elevation.npy", "a.done"}), 2);
  std::vector<std::string> left = Entries(dir_);
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{".b.elevation.npy.tmp.123.2",
                                            "a.elevation.npy"}));
}

TEST_F(LabelOutputsTest, RunInfoRoundTrips) {
  LabelRunInfo info;
  info.dataset = "/data/seq";
  info.shard_index = 2;
  info.shard_count = 5;
  info.num_frames = 9;
  info.num_finished = 8;
  info.num_failed = 1;
  info.options = "beta=0.3 lambda_r=2";
  std::string error;
  ASSERT_TRUE(WriteLabelRunInfo(dir_, info, &error)) << error;
  LabelRunInfo back;
  ASSERT_TRUE(ReadLabelRunInfo(dir_, &back, &error)) << error;
  EXPECT_EQ(back.options, "beta=0.3 lambda_r=2");
  EXPECT_EQ(back.dataset, "/data/seq");
  EXPECT_EQ(back.shard_index, 2);
  EXPECT_EQ(back.shard_count, 5);
  EXPECT_EQ(back.num_frames, 9);
  EXPECT_EQ(back.num_finished, 8);
  EXPECT_EQ(back.num_failed, 1);
  WriteText("label_run.json", "{\"dataset\": 3}");
  EXPECT_FALSE(ReadLabelRunInfo(dir_, &back, &error));
  EXPECT_TRUE(Contains(error, "label_run.json"));
  // The options of an older run (no key) are unknown: empty.
  WriteText("label_run.json",
            "{\"dataset\": \"/d\", \"shard\": {\"index\": 0, \"count\": 1}, "
            "\"frames\": 1, \"finished\": 1, \"failed\": 0}");
  ASSERT_TRUE(ReadLabelRunInfo(dir_, &back, &error)) << error;
  EXPECT_EQ(back.options, "");
  WriteText("label_run.json",
            "{\"dataset\": \"/d\", \"shard\": {\"index\": 0, \"count\": 1}, "
            "\"frames\": 1, \"finished\": 1, \"failed\": 0, \"options\": 5}");
  EXPECT_FALSE(ReadLabelRunInfo(dir_, &back, &error));
  EXPECT_TRUE(
      Contains(error, "label_run.json: field 'options': expected a string"))
      << error;
}

}  // namespace
}  // namespace fls3d
