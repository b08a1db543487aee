#include "label/label_frame.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "io/npy_file.h"
#include "io/png_image.h"
#include "label/label_outputs.h"
#include "test_support/label_test_util.h"
#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class LabelFrameTest : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    seq_ = MakeSampleCopies(Path("seq"), 1);
    out_ = Path("out");
    std::filesystem::create_directories(out_);
    std::string error;
    ASSERT_TRUE(LoadSequence(seq_, &sequence_, &error)) << error;
    sonar_ = std::make_unique<SonarModel>(sequence_.sonar);
    context_.reset(ceres::Context::Create());
  }

  std::string seq_, out_;
  Sequence sequence_;
  std::unique_ptr<SonarModel> sonar_;
  std::unique_ptr<ceres::Context> context_;
};

TEST_F(LabelFrameTest, LabelsAFrameAndRecordsItLast) {
  LabelRecord record;
  LabelFrame(LabelFrameOptions(), sequence_, *sonar_, 0, sequence_.triplets[0],
             context_.get(), out_, &record);
  ASSERT_EQ(record.status, kLabelOk) << record.error;
  EXPECT_EQ(record.frame, "c0_000000");
  EXPECT_EQ(record.image, "../seq/images/c0_000000.png");
  EXPECT_GT(record.final_cost, 0.0);
  LabelRecord done;
  std::string error;
  ASSERT_TRUE(ReadCompletionRecord(out_, "c0_000000", &done, &error)) << error;
  EXPECT_TRUE(IsFinished(out_, done));
  EXPECT_EQ(done.num_training_pixels, record.num_training_pixels);

  // The training mask: solved ∧ confident pixels (posterior σ below a tenth
  // of the aperture) of a usable, non-degenerate solve, the same in the PNG
  // and the .npy; σ finite and positive on it.
  Image elevation, mask_values, sigma;
  Mask mask;
  ASSERT_TRUE(ReadNpyFloat32(Path("out/" + record.elevation), 128, 32,
                             &elevation, &error));
  ASSERT_TRUE(ReadNpyFloat32(Path("out/" + record.mask_npy), 128, 32,
                             &mask_values, &error));
  ASSERT_EQ(record.sigma, "c0_000000.sigma.npy");
  ASSERT_TRUE(
      ReadNpyFloat32(Path("out/" + record.sigma), 128, 32, &sigma, &error));
  ASSERT_TRUE(ReadPngMask(Path("out/" + record.mask), 128, 32, &mask, &error));
  int on = 0;
  for (size_t p = 0; p < mask.size(); ++p) {
    EXPECT_EQ(mask_values.data()[p], mask[p] ? 1.0f : 0.0f);
    const double max_sigma = 0.1 * 2.0 * sonar_->max_elevation_rad();
    if (mask[p]) {
      EXPECT_TRUE(std::isfinite(elevation.data()[p])) << p;
      EXPECT_GT(sigma.data()[p], 0.0f) << p;
      EXPECT_LT(sigma.data()[p], max_sigma) << p;
    } else if (std::isfinite(elevation.data()[p])) {
      EXPECT_GE(sigma.data()[p], max_sigma) << p;
    }
    on += mask[p];
  }
  EXPECT_EQ(on, record.num_training_pixels);
  const nlohmann::json report =
      nlohmann::json::parse(ReadText(Path("out/" + record.report)));
  const int solved = report["pixels"]["solved"].get<int>();
  // The w_x triplet is observable, but not at every solved pixel.
  EXPECT_GT(on, solved / 20);
  EXPECT_LT(on, solved);
  const nlohmann::json diagnosis =
      nlohmann::json::parse(ReadText(Path("out/c0_000000.diagnosis.json")));
  EXPECT_EQ(report["label"]["status"], "ok");
  EXPECT_EQ(report["label"]["observable_fraction"].get<double>(),
            record.observable_fraction);
  EXPECT_LT(report["ground_truth"]["mae_rad"].get<double>(), 0.03);
  EXPECT_FALSE(diagnosis["degenerate"].get<bool>());
  EXPECT_EQ(diagnosis["observable_fraction"].get<double>(),
            record.observable_fraction);
}

TEST_F(LabelFrameTest, ADegenerateFrameIsLabelledWithAnEmptyTrainingMask) {
  // The sample's second triplet is a pure sway (t_x): Section III's
  // degenerate motion.
  LabelRecord record;
  LabelFrame(LabelFrameOptions(), sequence_, *sonar_, 1, sequence_.triplets[1],
             context_.get(), out_, &record);
  ASSERT_EQ(record.status, kLabelDegenerate) << record.error;
  EXPECT_EQ(record.num_training_pixels, 0);
  EXPECT_GE(record.observable_fraction, 0.0);
  EXPECT_LT(record.observable_fraction, 0.02);
  Mask mask;
  std::string error;
  ASSERT_TRUE(ReadPngMask(Path("out/" + record.mask), 128, 32, &mask, &error));
  EXPECT_EQ(std::count(mask.values().begin(), mask.values().end(), 1), 0);
  // Labelled, not dropped: elevation and σ are there, and it is finished.
  Image sigma;
  EXPECT_TRUE(
      ReadNpyFloat32(Path("out/" + record.sigma), 128, 32, &sigma, &error));
  LabelRecord done;
  ASSERT_TRUE(ReadCompletionRecord(out_, "c0_000001", &done, &error));
  EXPECT_TRUE(IsFinished(out_, done));
  EXPECT_EQ(done.status, kLabelDegenerate);
}

// Sources overlaid with a strong noise the target does not have (uniform
// ±0.5, clamped to [0, 1]): the motion still determines the elevation, but
// the solve's self-check finds the images unexplained (residuals about 5x
// the noise floor), the diagnosis calls the frame unexplained with the
// bounds' prior as σ, and the manifest says so instead of `ok` with an
// empty training mask.
TEST_F(LabelFrameTest, AnUnexplainedFrameSaysSoWithAnEmptyTrainingMask) {
  const Triplet& triplet = sequence_.triplets[0];
  uint32_t state = 12345;  // a fixed linear congruential sequence
  for (const std::string& name : {triplet.prev, triplet.next}) {
    const std::string path = sequence_.ImagePath(name);
    Image image;
    std::string error;
    ASSERT_TRUE(ReadPngImage(path, 128, 32, &image, &error)) << error;
    for (size_t p = 0; p < image.size(); ++p) {
      state = state * 1103515245u + 12345u;
      image.data()[p] +=
          static_cast<float>(((state >> 8) & 0xffff) / 65535.0 - 0.5);
    }
    ASSERT_TRUE(WritePngImage(path, image, 16, &error)) << error;
  }
  LabelRecord record;
  LabelFrame(LabelFrameOptions(), sequence_, *sonar_, 0, triplet,
             context_.get(), out_, &record);
  ASSERT_EQ(record.status, kLabelUnexplained) << record.error;
  EXPECT_EQ(record.num_training_pixels, 0);
  const nlohmann::json report =
      nlohmann::json::parse(ReadText(Path("out/" + record.report)));
  EXPECT_TRUE(report["fit"]["poor"].get<bool>());
  EXPECT_EQ(report["label"]["status"], "unexplained");
  const nlohmann::json diagnosis =
      nlohmann::json::parse(ReadText(Path("out/c0_000000.diagnosis.json")));
  EXPECT_EQ(diagnosis["verdict"], "unexplained");
  LabelRecord done;
  std::string error;
  ASSERT_TRUE(ReadCompletionRecord(out_, "c0_000000", &done, &error)) << error;
  EXPECT_TRUE(IsFinished(out_, done));
  EXPECT_EQ(done.status, kLabelUnexplained);
}

TEST_F(LabelFrameTest, OptionsNameTheBadField) {
  LabelFrameOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error)) << error;
  options.diagnosis.degenerate_below = 2.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_TRUE(Contains(error, "diagnosis.degenerate_below"));
  options = LabelFrameOptions();
  options.diagnosis.posterior = false;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_TRUE(Contains(error, "diagnosis.posterior"));
  options = LabelFrameOptions();
  options.solver.lambda_s = -1.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_TRUE(Contains(error, "solver.lambda_s"));
}

TEST_F(LabelFrameTest, AnUnreadableImageIsAFailedRecordNamingTheFile) {
  WriteText("seq/images/c0_000001_next.png", "not a png");
  LabelRecord record;
  LabelFrame(LabelFrameOptions(), sequence_, *sonar_, 1, sequence_.triplets[1],
             context_.get(), out_, &record);
  EXPECT_EQ(record.status, kLabelFailed);
  EXPECT_TRUE(Contains(record.error, "c0_000001_next.png"));
  EXPECT_TRUE(IsOneLine(record.error));
  EXPECT_TRUE(record.elevation.empty());
  LabelRecord done;
  std::string error;
  ASSERT_TRUE(ReadCompletionRecord(out_, "c0_000001", &done, &error)) << error;
  EXPECT_EQ(done.status, kLabelFailed);
  EXPECT_EQ(done.error, record.error);
  EXPECT_FALSE(IsFinished(out_, done));  // retried by the next run
  EXPECT_FALSE(std::filesystem::exists(Path("out/c0_000001.elevation.npy")));
}

}  // namespace
}  // namespace fls3d
