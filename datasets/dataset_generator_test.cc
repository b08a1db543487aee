#include "datasets/dataset_generator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "io/atomic_file.h"
#include "io/npy_file.h"
#include "io/sequence.h"

namespace fls3d {
namespace {

std::string SourcePath(const std::string& relative) {
  return std::string(FLS3D_SOURCE_DIR) + "/" + relative;
}

std::string TempFolder(const std::string& tag) {
  char pattern[] = "/tmp/fls3d_datasets_XXXXXX";
  const char* made = mkdtemp(pattern);
  EXPECT_NE(made, nullptr);
  return std::string(made) + "/" + tag;
}

std::string Read(const std::string& path) {
  std::string bytes, error;
  EXPECT_TRUE(ReadFileToString(path, &bytes, &error)) << error;
  return bytes;
}

// Every file the sample sequence holds, relative to its root.
std::vector<std::string> SampleFiles(const Sequence& sequence) {
  std::vector<std::string> files = {"sonar.json", "frames.csv", "triplets.csv"};
  std::set<std::string> targets;
  for (const Triplet& t : sequence.triplets) targets.insert(t.target);
  for (const FramePose& frame : sequence.frames) {
    files.push_back("images/" + frame.name + ".png");
    files.push_back("masks/" + frame.name + ".png");
    files.push_back("preview/" + frame.name + ".png");
    if (targets.count(frame.name)) {
      files.push_back("elevation/" + frame.name + ".npy");
      files.push_back("elevation_spread/" + frame.name + ".npy");
      files.push_back("hits/" + frame.name + ".npy");
      files.push_back("surface/" + frame.name + ".ply");
    }
  }
  return files;
}

TEST(DatasetGeneratorTest, RegeneratingTheShippedSampleIsByteIdentical) {
  Recipe recipe;
  std::string error;
  ASSERT_TRUE(
      ReadRecipe(SourcePath("datasets/recipes/sample.json"), &recipe, &error))
      << error;
  const std::string shipped = SourcePath("datasets/sample");
  Sequence sequence;
  ASSERT_TRUE(LoadSequence(shipped, &sequence, &error)) << error;
  ASSERT_EQ(sequence.triplets.size(), 2u);
  // Regenerate with one thread and with two: both must equal the shipped files.
  for (int threads : {1, 2}) {
    const std::string out = TempFolder("sample");
    GenerateOptions options;
    options.split = "test";
    options.num_threads = threads;
    GenerateSummary summary;
    ASSERT_TRUE(GenerateSequence(recipe, options, out, &summary, &error))
        << error;
    EXPECT_EQ(summary.frames, 6);
    for (const std::string& file : SampleFiles(sequence)) {
      EXPECT_TRUE(Read(JoinPath(shipped, file)) == Read(JoinPath(out, file)))
          << file << " differs (threads = " << threads << ")";
    }
  }
}

TEST(DatasetGeneratorTest, SampleHasGroundTruthAndFormatLayout) {
  std::string error;
  Sequence sequence;
  ASSERT_TRUE(LoadSequence(SourcePath("datasets/sample"), &sequence, &error))
      << error;
  ASSERT_EQ(sequence.frames.size(), 6u);
  for (const Triplet& t : sequence.triplets) {
    Image image, elevation;
    ASSERT_TRUE(LoadImage(sequence, t.target, &image, &error)) << error;
    bool present = false;
    ASSERT_TRUE(LoadGroundTruthElevation(sequence, t.target, &elevation,
                                         &present, &error))
        << error;
    ASSERT_TRUE(present);
    Mask mask;
    ASSERT_TRUE(LoadMask(sequence, t.target, image, &mask, &error)) << error;
    int signal = 0, with_truth = 0;
    for (size_t k = 0; k < mask.size(); ++k) {
      signal += mask[k];
      const float phi = elevation.data()[k];
      if (mask[k] && std::isfinite(phi)) {
        ++with_truth;
        EXPECT_LE(std::abs(phi), DegToRad(7.0) + 1e-6);
      }
    }
    EXPECT_GT(signal, 0.7 * mask.size());  // the seabed fills the image
    EXPECT_EQ(with_truth, signal);         // every signal pixel has truth
    // The dense surface: one polyline or more per beam, none for sources.
    SurfacePolylines surface;
    ASSERT_TRUE(
        LoadGroundTruthSurface(sequence, t.target, &surface, &present, &error))
        << error;
    ASSERT_TRUE(present) << sequence.SurfacePath(t.target);
    EXPECT_GT(surface.vertices.size(), 100u * sequence.sonar.num_beams);
    EXPECT_GE(surface.vertices.size() - surface.edges.size(),
              static_cast<size_t>(sequence.sonar.num_beams));
    ASSERT_TRUE(
        LoadGroundTruthSurface(sequence, t.prev, &surface, &present, &error))
        << error;
    EXPECT_FALSE(present);
  }
}

TEST(DatasetGeneratorTest, RefusesToOverwriteAndRejectsUnknownSplit) {
  Recipe recipe;
  std::string error;
  ASSERT_TRUE(
      ReadRecipe(SourcePath("datasets/recipes/sample.json"), &recipe, &error));
  GenerateOptions options;
  GenerateSummary summary;
  EXPECT_FALSE(GenerateSequence(recipe, options, SourcePath("datasets/sample"),
                                &summary, &error));
  EXPECT_NE(error.find("refusing to overwrite"), std::string::npos) << error;
  options.split = "train";  // the sample recipe only has a test split
  EXPECT_FALSE(
      GenerateSequence(recipe, options, TempFolder("x"), &summary, &error));
  EXPECT_NE(error.find("splits.train"), std::string::npos) << error;
}

}  // namespace
}  // namespace fls3d

namespace fls3d {
namespace {

// Navigation noise: images from the true poses (as without noise),
// frames.csv perturbed with its σ columns, frames_true.csv the truth.
TEST(DatasetGeneratorTest, PoseNoiseRendersTruthAndWritesPerturbedPoses) {
  Recipe recipe;
  std::string error;
  ASSERT_TRUE(
      ReadRecipe(SourcePath("datasets/recipes/sample.json"), &recipe, &error))
      << error;
  const std::string exact = TempFolder("exact"), noisy = TempFolder("noisy");
  GenerateOptions options;
  options.triplets = 1;
  GenerateSummary summary;
  ASSERT_TRUE(GenerateSequence(recipe, options, exact, &summary, &error))
      << error;
  options.pose_noise_rot_deg = 0.3;
  options.pose_noise_trans_m = 0.005;
  ASSERT_TRUE(GenerateSequence(recipe, options, noisy, &summary, &error))
      << error;
  Sequence given, truth;
  ASSERT_TRUE(LoadSequence(noisy, &given, &error)) << error;
  ASSERT_TRUE(LoadSequence(exact, &truth, &error)) << error;
  std::vector<FramePose> true_frames;
  ASSERT_TRUE(
      ReadFramesCsv(JoinPath(noisy, kTrueFramesFile), &true_frames, &error))
      << error;
  EXPECT_FALSE(std::filesystem::exists(JoinPath(exact, kTrueFramesFile)));
  ASSERT_EQ(given.frames.size(), 3u);
  ASSERT_EQ(true_frames.size(), 3u);
  for (size_t f = 0; f < 3; ++f) {
    const std::string& name = truth.frames[f].name;
    EXPECT_EQ(Read(JoinPath(exact, "images/" + name + ".png")),
              Read(JoinPath(noisy, "images/" + name + ".png")))
        << name;
    EXPECT_EQ(true_frames[f].world_from_sonar.translation,
              truth.frames[f].world_from_sonar.translation);
    EXPECT_EQ(truth.frames[f].rot_sigma_rad, 0.0);
    EXPECT_NEAR(given.frames[f].rot_sigma_rad, 0.3 * M_PI / 180.0, 1e-12);
    EXPECT_NEAR(given.frames[f].trans_sigma_m, 0.005, 1e-15);
    // The error in the frame's own axes: (true)⁻¹ · given = Exp(ω, δt).
    const Rigid3d error_pose = SourceFromTarget(
        true_frames[f].world_from_sonar, given.frames[f].world_from_sonar);
    const double angle =
        Eigen::AngleAxisd(error_pose.rotation).angle() * 180.0 / M_PI;
    const double shift = error_pose.translation.norm();
    EXPECT_GT(angle, 1e-4) << name;
    EXPECT_LT(angle, 6 * 0.3 * std::sqrt(3.0)) << name;
    EXPECT_GT(shift, 1e-6) << name;
    EXPECT_LT(shift, 6 * 0.005 * std::sqrt(3.0)) << name;
  }
  options.pose_noise_trans_m = 0.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("both 0 or both > 0"), std::string::npos) << error;
}

}  // namespace
}  // namespace fls3d
