#include "distill/distill_state.h"

#include <gtest/gtest.h>

#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class DistillStateTest : public TempDirTest {};

TEST_F(DistillStateTest, StateReadsBackAsWritten) {
  DistillState state;
  state.fingerprint = "abc123";
  state.epochs_done = 2;
  state.best_epoch = 2;
  state.best_score = 0.0071;
  state.optimizer_phase = "distill";
  state.history = {{1, "distill", 0.02, 0.012, 0.011, 5.5},
                   {2, "distill", 0.015, 0.0071, -1.0, 5.25}};
  std::string error;
  ASSERT_TRUE(WriteDistillState(Path("state.json"), state, &error)) << error;
  DistillState back;
  ASSERT_TRUE(ReadDistillState(Path("state.json"), &back, &error)) << error;
  EXPECT_EQ(back.fingerprint, "abc123");
  EXPECT_EQ(back.epochs_done, 2);
  EXPECT_EQ(back.best_epoch, 2);
  EXPECT_DOUBLE_EQ(back.best_score, 0.0071);
  EXPECT_EQ(back.optimizer_phase, "distill");
  ASSERT_EQ(back.history.size(), 2u);
  EXPECT_EQ(back.history[1].phase, "distill");
  EXPECT_DOUBLE_EQ(back.history[1].val_mae_label_rad, 0.0071);
  EXPECT_DOUBLE_EQ(back.history[1].val_mae_truth_rad, -1.0);
  EXPECT_DOUBLE_EQ(back.history[0].seconds, 5.5);
}

TEST_F(DistillStateTest, BadStateFilesAreErrorsNamingFileAndField) {
  std::string error;
  DistillState state;
  const std::string bad_json = WriteText("bad.json", "{not json");
  EXPECT_FALSE(ReadDistillState(bad_json, &state, &error));
  EXPECT_TRUE(Contains(error, bad_json));
  EXPECT_TRUE(IsOneLine(error));
  const std::string missing =
      WriteText("missing.json", R"({"fingerprint": "x", "epochs_done": 0})");
  EXPECT_FALSE(ReadDistillState(missing, &state, &error));
  EXPECT_TRUE(Contains(error, "best_epoch"));
  const std::string mismatch =
      WriteText("mismatch.json",
                R"({"fingerprint": "x", "epochs_done": 3, "best_epoch": 1,
          "best_score": 0.1, "optimizer_phase": "distill", "history": []})");
  EXPECT_FALSE(ReadDistillState(mismatch, &state, &error));
  EXPECT_TRUE(Contains(error, "epochs_done"));
  EXPECT_FALSE(ReadDistillState(Path("absent.json"), &state, &error));
  EXPECT_TRUE(Contains(error, "absent.json"));
}

TEST_F(DistillStateTest, HistoryCsvLeavesUnknownValuesEmpty) {
  const std::string csv =
      DistillHistoryCsv({{1, "finetune", 0.15, 0.0077, -1.0, 28.0}});
  EXPECT_EQ(csv,
            "epoch,phase,train_loss,val_mae_label_rad,val_mae_truth_rad,"
            "seconds\n1,finetune,0.15,0.0077,,28\n");
}

}  // namespace
}  // namespace fls3d
