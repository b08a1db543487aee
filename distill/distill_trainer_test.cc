#include "distill/distill_trainer.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "distill/distill_state.h"
#include "distill/label_set.h"
#include "io/atomic_file.h"
#include "label/label_run.h"
#include "test_support/label_test_util.h"

namespace fls3d {
namespace {

namespace fs = std::filesystem;

// One labelled copy of the sample per test suite: 3 w_x triplets with
// training pixels and 3 degenerate t_x triplets, 128 x 32.
class DistillTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string((fs::temp_directory_path() /
                             ("fls3d_distill_" + std::to_string(::getpid())))
                                .string());
    fs::remove_all(*root_);
    MakeSampleCopies(*root_ + "/seq", 3);
    LabelRunOptions options;
    options.num_workers = 2;
    LabelRunSummary summary;
    std::string error;
    ASSERT_TRUE(RunLabelling(options, *root_ + "/seq", *root_ + "/labels",
                             &summary, &error))
        << error;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  void SetUp() override {
    torch::set_num_threads(1);
    std::string error;
    ASSERT_TRUE(LoadLabelSet({Labels()}, LabelSetOptions(), &set_, &error))
        << error;
  }
  static std::string Labels() { return *root_ + "/labels"; }
  std::string Model(const std::string& name) {
    const std::string dir =
        *root_ + "/" +
        ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::create_directories(dir);
    return dir + "/" + name;
  }
  static DistillOptions SmallOptions() {
    DistillOptions options;
    options.net.base_channels = 4;
    options.net.levels = 3;
    options.epochs = 4;
    options.batch_size = 2;
    options.val_fraction = 0.34;
    return options;
  }

  static std::string* root_;
  LabelSet set_;
};
std::string* DistillTest::root_ = nullptr;

TEST_F(DistillTest, LabelSetHoldsTheUsableFramesWithWeights) {
  EXPECT_EQ(set_.num_rows_read, 6);
  // The t_x copies are degenerate: no training pixel, left out.
  ASSERT_EQ(set_.frames.size(), 3u);
  EXPECT_EQ(set_.num_left_out, 3);
  EXPECT_TRUE(set_.has_truth);
  EXPECT_GT(set_.sigma_ref_rad, 0.0);
  for (const DistillFrame& f : set_.frames) {
    EXPECT_EQ(f.image.sizes(), (std::vector<int64_t>{1, 128, 32}));
    EXPECT_EQ(f.sources.sizes(), (std::vector<int64_t>{2, 1, 128, 32}));
    EXPECT_GE(f.weight.min().item<double>(), 0.0);
    EXPECT_LE(f.weight.max().item<double>(), LabelSetOptions().max_weight);
    // Weights are about 1 on a typical training pixel (σ_ref is the median).
    const torch::Tensor w = f.weight.masked_select(f.weight > 0);
    EXPECT_GT(w.numel(), 100);
    EXPECT_NEAR(w.median().item<double>(), 1.0, 0.5);
    // Labels live only where the weight is non-zero.
    EXPECT_EQ((f.label.abs() * (f.weight == 0)).sum().item<double>(), 0.0);
    EXPECT_LE(f.label.abs().max().item<double>(), DegToRad(7.0) + 1e-6);
  }
}

TEST_F(DistillTest, ValidationFramesAreSpreadAndDeterministic) {
  EXPECT_EQ(ValidationFrames(10, 0.1), (std::vector<int>{9}));
  EXPECT_EQ(ValidationFrames(10, 0.2), (std::vector<int>{4, 9}));
  EXPECT_EQ(ValidationFrames(3, 0.34), (std::vector<int>{2}));
  EXPECT_TRUE(ValidationFrames(10, 0.0).empty());
  EXPECT_TRUE(ValidationFrames(1, 0.5).empty());
}

TEST_F(DistillTest, DistillingBeatsTheConstantPredictionOnHeldOutFrames) {
  DistillOptions options = SmallOptions();
  options.epochs = 40;
  DistillSummary summary;
  std::string error;
  const std::string model = Model("model.pt");
  ASSERT_TRUE(RunDistillation(options, set_, model, &summary, &error)) << error;
  ASSERT_EQ(summary.history.size(), 40u);
  EXPECT_EQ(summary.num_val_frames, 1);
  ASSERT_GT(summary.best_epoch, 0);
  // The first epoch predicts about the labels' mean; the best one must do
  // clearly better on the held-out frame.
  const double first = summary.history.front().val_mae_label_rad;
  const double best = summary.history[summary.best_epoch - 1].val_mae_label_rad;
  EXPECT_GT(first, 0.0);
  EXPECT_LT(best, 0.7 * first) << "first " << first << " best " << best;
  EXPECT_GE(summary.history.back().val_mae_truth_rad, 0.0);
  EXPECT_TRUE(fs::exists(model));
  EXPECT_TRUE(fs::exists(model + ".history.csv"));
  torch::jit::Module net;
  EaeNetInfo info;
  ASSERT_TRUE(LoadEaeNet(model, &net, &info, &error)) << error;
  EXPECT_EQ(info.rows, 128);
}

TEST_F(DistillTest, AnInterruptedRunResumesToTheSameModel) {
  DistillOptions options = SmallOptions();
  options.finetune_epochs = 2;
  std::string error;
  DistillSummary whole;
  const std::string a = Model("a.pt");
  ASSERT_TRUE(RunDistillation(options, set_, a, &whole, &error)) << error;
  ASSERT_EQ(whole.history.size(), 6u);

  // Stopped after 3 epochs (inside the distill phase), then after 2 more
  // (inside fine-tuning), then finished.
  const std::string b = Model("b.pt");
  DistillSummary part;
  options.max_epochs_this_run = 3;
  ASSERT_TRUE(RunDistillation(options, set_, b, &part, &error)) << error;
  EXPECT_EQ(part.history.size(), 3u);
  EXPECT_FALSE(fs::exists(b)) << "the model is written only when finished";
  options.max_epochs_this_run = 2;
  ASSERT_TRUE(RunDistillation(options, set_, b, &part, &error)) << error;
  EXPECT_EQ(part.resumed_epochs, 3);
  options.max_epochs_this_run = 0;
  ASSERT_TRUE(RunDistillation(options, set_, b, &part, &error)) << error;
  EXPECT_EQ(part.resumed_epochs, 5);
  ASSERT_EQ(part.history.size(), 6u);
  for (size_t e = 0; e < 6; ++e) {
    EXPECT_EQ(part.history[e].phase, whole.history[e].phase);
    EXPECT_NEAR(part.history[e].train_loss, whole.history[e].train_loss,
                1e-5 * std::abs(whole.history[e].train_loss) + 1e-9)
        << "epoch " << e + 1;
  }
  EXPECT_EQ(part.history[5].phase, "finetune");
  EXPECT_TRUE(std::isfinite(part.history[5].train_loss));

  torch::jit::Module net_a, net_b;
  EaeNetInfo info;
  ASSERT_TRUE(LoadEaeNet(a, &net_a, &info, &error)) << error;
  ASSERT_TRUE(LoadEaeNet(b, &net_b, &info, &error)) << error;
  const torch::Tensor images = torch::stack({set_.frames[0].image});
  EXPECT_TRUE(torch::allclose(RunEaeNet(net_a, images),
                              RunEaeNet(net_b, images), 1e-5, 1e-6));
}

TEST_F(DistillTest, ACheckpointOfOtherOptionsIsRefused) {
  DistillOptions options = SmallOptions();
  options.epochs = 1;
  std::string error;
  DistillSummary summary;
  const std::string model = Model("model.pt");
  ASSERT_TRUE(RunDistillation(options, set_, model, &summary, &error));
  options.learning_rate = 1e-2;
  EXPECT_FALSE(RunDistillation(options, set_, model, &summary, &error));
  EXPECT_NE(error.find(model + ".ckpt"), std::string::npos) << error;
}

TEST_F(DistillTest, OptionsCheckNamesTheField) {
  std::string error;
  DistillOptions options;
  EXPECT_TRUE(options.Check(&error)) << error;
  options.batch_size = 0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("batch_size"), std::string::npos);
  options = DistillOptions();
  options.val_fraction = 0.9;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("val_fraction"), std::string::npos);
  options = DistillOptions();
  options.epochs = 0;
  EXPECT_FALSE(options.Check(&error));
  options = DistillOptions();
  options.loss.beta = -1;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("beta"), std::string::npos);
}

TEST_F(DistillTest, MissingLabelsAreAnErrorNamingTheFile) {
  LabelSet set;
  std::string error;
  EXPECT_FALSE(
      LoadLabelSet({*root_ + "/nowhere"}, LabelSetOptions(), &set, &error));
  EXPECT_NE(error.find("nowhere/manifest.csv"), std::string::npos) << error;
}

}  // namespace
}  // namespace fls3d
