#include "writers/eval_outputs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class EvalOutputsTest : public TempDirTest {
 protected:
  // Two frames on a 16x8 sonar: a 0.0004 rad offset, and an empty prediction
  // (whose chamfer distance is undefined).
  std::vector<FrameMetrics> Frames() {
    SonarGeometry g;
    g.num_range_bins = 16;
    g.num_beams = 8;
    const SonarModel sonar(g);
    const Image truth(16, 8, 0.05f);
    std::vector<FrameMetrics> frames(2);
    std::string error;
    EXPECT_TRUE(EvaluateFrame(sonar, "a", Image(16, 8, 0.0504f), truth,
                              EvalOptions(), &frames[0], &error));
    EXPECT_TRUE(EvaluateFrame(sonar, "b", Image(16, 8, std::nanf("")), truth,
                              EvalOptions(), &frames[1], &error));
    return frames;
  }
};

TEST_F(EvalOutputsTest, CsvJsonAndMarkdownAgree) {
  const std::vector<FrameMetrics> frames = Frames();
  const std::vector<MetricAggregate> aggregate = AggregateMetrics(frames);
  const std::string csv = EvalFramesCsv(frames);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "frame,num_truth_pixels,num_compared_pixels,coverage,mae_rad,"
            "median_abs_error_rad,num_predicted_points,num_truth_points,"
            "accuracy_m2,completeness_m2,chamfer,precision_1mm,recall_1mm,"
            "fscore_1mm,precision_3mm,recall_3mm,fscore_3mm");
  EXPECT_NE(csv.find("\na,128,128,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nb,128,0,0,nan,nan,0,128,nan,nan,nan,nan,0,0,nan,0,0\n"),
            std::string::npos)
      << csv;
  const std::string summary = EvalSummaryCsv(aggregate);
  EXPECT_NE(summary.find("\ncount,2,2,2,1,1,2,2,1,1,1,1,2,2,1,2,2\n"),
            std::string::npos)
      << summary;

  const nlohmann::json j = nlohmann::json::parse(
      EvalJson({"seq", "pred"}, EvalOptions(), frames, aggregate));
  EXPECT_EQ(j["num_frames"], 2);
  EXPECT_TRUE(j["frames"][1]["chamfer"].is_null());
  EXPECT_TRUE(j["frames"][0]["num_truth_points"].is_number_integer());
  EXPECT_DOUBLE_EQ(j["frames"][0]["fscore_1mm"].get<double>(), 5.0 / 16);
  // The f-score mean over both frames: (5/16 + 0) / 2.
  EXPECT_DOUBLE_EQ(j["aggregate"]["fscore_1mm"]["mean"].get<double>(),
                   5.0 / 32);
  EXPECT_EQ(j["aggregate"]["chamfer"]["count"], 1);

  const std::string md = EvalMarkdown(frames, aggregate);
  EXPECT_NE(md.find("| frame | MAE [rad] | CD (ν = 500) [m²] | f-score < 1 mm "
                    "[%] | f-score < 3 mm [%] | coverage [%] |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| a | 0.0004 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 31.25 | 100.00 | 100.0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | nan | nan | 0.00 | 0.00 | 0.0 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| **median** | 0.0004 |"), std::string::npos) << md;
}

TEST_F(EvalOutputsTest, WritesTheFourFiles) {
  std::string error;
  ASSERT_TRUE(
      WriteEvalOutputs(dir_, {"seq", "pred"}, EvalOptions(), Frames(), &error))
      << error;
  for (const char* file :
       {"eval_frames.csv", "eval_summary.csv", "eval.json", "eval.md"}) {
    EXPECT_TRUE(std::filesystem::exists(Path(file))) << file;
  }
  EXPECT_FALSE(WriteEvalOutputs(Path("no/such/folder"), {"seq", "pred"},
                                EvalOptions(), Frames(), &error));
  EXPECT_NE(error.find("eval_frames.csv"), std::string::npos) << error;
}

// Issue 21, case 4: a full disk left a new eval_frames.csv beside the old
// eval.json; now the old set stays whole.
TEST_F(EvalOutputsTest, AFullDiskLeavesTheOldSetWhole) {
  const std::vector<FrameMetrics> frames = Frames();
  std::string error;
  ASSERT_TRUE(WriteEvalOutputs(dir_, {"seq", "pred"}, EvalOptions(),
                               {frames[0]}, &error));
  const std::string old_frames = ReadText(Path("eval_frames.csv"));
  const std::string new_frames = EvalFramesCsv(frames);
  const std::string new_json = EvalJson({"seq", "pred"}, EvalOptions(), frames,
                                        AggregateMetrics(frames));
  ASSERT_NE(old_frames, new_frames);
  ASSERT_GT(new_json.size(), new_frames.size() + 16);
  {
    // Room for the new eval_frames.csv, not for the new eval.json.
    FileSizeLimit full(new_frames.size() + 8);
    EXPECT_FALSE(
        WriteEvalOutputs(dir_, {"seq", "pred"}, EvalOptions(), frames, &error));
  }
  EXPECT_TRUE(Contains(error, "write failed")) << error;
  EXPECT_EQ(ReadText(Path("eval_frames.csv")), old_frames);
  EXPECT_EQ(Entries(dir_).size(), 4u);  // the old four, no temporaries
}

}  // namespace
}  // namespace fls3d
