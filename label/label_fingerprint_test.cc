#include "label/label_fingerprint.h"

#include <gtest/gtest.h>

namespace fls3d {
namespace {

// Issue 16: refine_motion's options change the labels, so they belong in
// the fingerprint; without refine_motion the text is what it was.
TEST(LabelFingerprintTest, RefineMotionOptionsChangeTheOptionsText) {
  LabelFrameOptions options;
  const std::string plain = LabelOptionsText(options);
  EXPECT_EQ(plain.find("refine_motion"), std::string::npos) << plain;
  options.solver.refine_motion = true;
  const std::string refined = LabelOptionsText(options);
  EXPECT_NE(refined, plain);
  options.solver.calibrate_motion_prior = false;
  EXPECT_NE(LabelOptionsText(options), refined);
  options.solver.calibrate_motion_prior = true;
  options.solver.motion_prior_translation_m = 0.002;
  EXPECT_NE(LabelOptionsText(options), refined);
}

// The photometric model, the sweep's cost and the self-check's thresholds
// change the labels, so each changes the text.
TEST(LabelFingerprintTest, PhotometricAndSweepOptionsChangeTheOptionsText) {
  const std::string plain = LabelOptionsText(LabelFrameOptions());
  LabelFrameOptions options;
  options.solver.photometric_model = false;
  EXPECT_NE(LabelOptionsText(options), plain);
  options = LabelFrameOptions();
  options.solver.gain_field.range_nodes = 8;
  EXPECT_NE(LabelOptionsText(options), plain);
  options = LabelFrameOptions();
  options.solver.sweep.cost = SweepCost::kL1;  // not the default
  EXPECT_NE(LabelOptionsText(options), plain);
  options = LabelFrameOptions();
  options.solver.fit.max_flat_share = 0.5;
  EXPECT_NE(LabelOptionsText(options), plain);
}

// The scales' discrepancy changes σ, hence the training mask.
TEST(LabelFingerprintTest, ScaleDiscrepancyChangesTheOptionsText) {
  const std::string plain = LabelOptionsText(LabelFrameOptions());
  LabelFrameOptions options;
  options.diagnosis.scale_discrepancy = !options.diagnosis.scale_discrepancy;
  EXPECT_NE(LabelOptionsText(options), plain);
  options = LabelFrameOptions();
  options.diagnosis.scale_discrepancy_iterations += 1;
  EXPECT_NE(LabelOptionsText(options), plain);
}

// The training mask's σ threshold and refine_motion's alignment options
// change the labels too; they were missing, so a library run resumed with
// another max_sigma_fraction reused masks cut at the old one. The defaults
// keep the text as it was (the fingerprints of existing folders stay).
TEST(LabelFingerprintTest, MaskThresholdAndMotionAlignmentChangeTheText) {
  const std::string plain = LabelOptionsText(LabelFrameOptions());
  LabelFrameOptions options;
  options.max_sigma_fraction = 0.2;
  EXPECT_NE(LabelOptionsText(options), plain);
  options = LabelFrameOptions();
  options.solver.refine_motion = true;
  const std::string refined = LabelOptionsText(options);
  EXPECT_EQ(refined.find("alignment"), std::string::npos) << refined;
  options.solver.motion_alignment_iterations = 3;
  const std::string aligned = LabelOptionsText(options);
  EXPECT_NE(aligned, refined);
  options.solver.motion_alignment_starts_level = false;
  EXPECT_NE(LabelOptionsText(options), aligned);
  options = LabelFrameOptions();
  options.solver.refine_motion = true;
  options.solver.motion_coarsest_level_only = true;
  EXPECT_NE(LabelOptionsText(options), refined);
}

}  // namespace
}  // namespace fls3d
