#include "datasets/dataset_generator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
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
