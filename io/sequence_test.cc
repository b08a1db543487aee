#include "io/sequence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "io/png_image.h"
#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class SequenceTest : public TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    root_ = Path("seq");
    sonar_.num_range_bins = 6;
    sonar_.num_beams = 4;
    for (const char* name : {"f0", "f1", "f2", "f3"}) {
      FramePose frame;
      frame.name = name;
      frame.world_from_sonar.translation.x() = 0.1 * frames_.size();
      frames_.push_back(frame);
    }
  }

  // A complete sequence folder: metadata plus an image per frame (frame f1
  // also with a mask and ground-truth elevation).
  void WriteSequence(const std::vector<Triplet>& triplets = {}) {
    std::string error;
    ASSERT_TRUE(WriteSequenceMetadata(root_, sonar_, frames_, triplets, &error))
        << error;
    for (const FramePose& frame : frames_) {
      const bool full = frame.name == "f1";
      ASSERT_TRUE(WriteFrame(root_, frame.name, TestImage(),
                             full ? &mask_ : nullptr,
                             full ? &elevation_ : nullptr, &error))
          << error;
    }
  }

  Image TestImage() const {
    Image image(6, 4);
    for (size_t i = 0; i < image.size(); ++i) {
      image.data()[i] = i % 3 == 0 ? 0.0f : static_cast<float>(i) / 65535.0f;
    }
    return image;
  }

  Sequence Load() {
    Sequence sequence;
    std::string error;
    EXPECT_TRUE(LoadSequence(root_, &sequence, &error)) << error;
    return sequence;
  }

  std::string root_;
  SonarGeometry sonar_;
  std::vector<FramePose> frames_;
  Mask mask_ = Mask(6, 4, 1);
  Image elevation_ = Image(6, 4, 0.05f);
};

TEST_F(SequenceTest, WritesFormatLayout) {
  WriteSequence({{"f1", "f0", "f3"}});
  for (const char* path :
       {"sonar.json", "frames.csv", "triplets.csv", "images/f0.png",
        "images/f3.png", "masks/f1.png", "elevation/f1.npy"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(root_ + "/" + path)) << path;
  }
  EXPECT_FALSE(std::filesystem::exists(root_ + "/masks/f0.png"));
  EXPECT_TRUE(std::filesystem::is_directory(root_ + "/elevation"));
}

TEST_F(SequenceTest, LoadsMetadataAndDefaultTriplets) {
  WriteSequence();
  EXPECT_FALSE(std::filesystem::exists(root_ + "/triplets.csv"));
  const Sequence sequence = Load();
  EXPECT_EQ(sequence.root, root_);
  EXPECT_EQ(sequence.sonar.num_range_bins, 6);
  EXPECT_EQ(sequence.sonar.num_beams, 4);
  ASSERT_EQ(sequence.frames.size(), 4u);
  EXPECT_EQ(sequence.frames[3].world_from_sonar.translation.x(), 0.1 * 3);
  ASSERT_EQ(sequence.triplets.size(), 2u);
  EXPECT_EQ(sequence.triplets[0].target, "f1");
  EXPECT_EQ(sequence.triplets[1].next, "f3");
  EXPECT_EQ(sequence.FrameIndex("f2"), 2);
  EXPECT_EQ(sequence.FrameIndex("nope"), -1);
  EXPECT_EQ(sequence.ImagePath("f2"), root_ + "/images/f2.png");
  EXPECT_EQ(sequence.MaskPath("f2"), root_ + "/masks/f2.png");
  EXPECT_EQ(sequence.ElevationPath("f2"), root_ + "/elevation/f2.npy");
}

TEST_F(SequenceTest, LoadsTripletsCsv) {
  WriteSequence({{"f2", "f0", "f3"}});
  const Sequence sequence = Load();
  ASSERT_EQ(sequence.triplets.size(), 1u);
  EXPECT_EQ(sequence.triplets[0].target, "f2");
  EXPECT_EQ(sequence.triplets[0].prev, "f0");
}

TEST_F(SequenceTest, SelectsTriplets) {
  WriteSequence();
  const Sequence sequence = Load();
  std::vector<Triplet> triplets;
  std::string error;
  ASSERT_TRUE(SelectTriplets(sequence, "", &triplets, &error)) << error;
  EXPECT_EQ(triplets.size(), 2u);
  ASSERT_TRUE(SelectTriplets(sequence, "f2", &triplets, &error)) << error;
  ASSERT_EQ(triplets.size(), 1u);
  EXPECT_EQ(triplets[0].target, "f2");
  EXPECT_FALSE(SelectTriplets(sequence, "f0", &triplets, &error));
  EXPECT_TRUE(Contains(error, "frame 'f0' is not the target"));
  EXPECT_FALSE(SelectTriplets(sequence, "zz", &triplets, &error));
  EXPECT_TRUE(Contains(error, "frames.csv: no frame named 'zz'"));
}

TEST_F(SequenceTest, SelectWithoutTripletsIsAnError) {
  frames_.resize(2);
  WriteSequence();
  const Sequence sequence = Load();
  std::vector<Triplet> triplets;
  std::string error;
  EXPECT_FALSE(SelectTriplets(sequence, "", &triplets, &error));
  EXPECT_TRUE(Contains(error, root_ + ": no triplets"));
}

TEST_F(SequenceTest, LoadsImageMaskAndElevation) {
  WriteSequence();
  const Sequence sequence = Load();
  std::string error;
  Image image;
  ASSERT_TRUE(LoadImage(sequence, "f1", &image, &error)) << error;
  EXPECT_EQ(image.values(), TestImage().values());

  Mask mask;
  ASSERT_TRUE(LoadMask(sequence, "f1", image, &mask, &error)) << error;
  EXPECT_EQ(mask, mask_);  // from masks/f1.png: all ones
  ASSERT_TRUE(LoadMask(sequence, "f0", image, &mask, &error)) << error;
  ASSERT_EQ(mask.size(), image.size());
  for (size_t i = 0; i < image.size(); ++i) {  // from the threshold
    EXPECT_EQ(mask[i], image.data()[i] > kDefaultMaskThreshold ? 1 : 0) << i;
  }

  Image elevation;
  bool present = false;
  ASSERT_TRUE(
      LoadGroundTruthElevation(sequence, "f1", &elevation, &present, &error))
      << error;
  EXPECT_TRUE(present);
  EXPECT_EQ(elevation.values(), elevation_.values());
  ASSERT_TRUE(
      LoadGroundTruthElevation(sequence, "f0", &elevation, &present, &error))
      << error;
  EXPECT_FALSE(present);
  EXPECT_TRUE(elevation.empty());
}

TEST_F(SequenceTest, ThresholdMaskSeparatesSignal) {
  WriteSequence();
  const Sequence sequence = Load();
  Image image(6, 4, 0.0f);
  image(2, 3) = 0.5f;
  image(4, 1) = 0.009f;  // below the threshold
  Mask mask;
  std::string error;
  ASSERT_TRUE(LoadMask(sequence, "f2", image, &mask, &error)) << error;
  Mask expected(6, 4);
  expected(2, 3) = 1;
  EXPECT_EQ(mask, expected);
}

TEST_F(SequenceTest, MissingSonarJson) {
  WriteSequence();
  std::filesystem::remove(root_ + "/sonar.json");
  Sequence sequence;
  std::string error;
  EXPECT_FALSE(LoadSequence(root_, &sequence, &error));
  EXPECT_TRUE(Contains(error, root_ + "/sonar.json"));
}

TEST_F(SequenceTest, MissingFramesCsv) {
  WriteSequence();
  std::filesystem::remove(root_ + "/frames.csv");
  Sequence sequence;
  std::string error;
  EXPECT_FALSE(LoadSequence(root_, &sequence, &error));
  EXPECT_TRUE(Contains(error, root_ + "/frames.csv"));
}

TEST_F(SequenceTest, MissingFolder) {
  Sequence sequence;
  std::string error;
  EXPECT_FALSE(LoadSequence(Path("nowhere"), &sequence, &error));
  EXPECT_TRUE(Contains(error, Path("nowhere")));
}

TEST_F(SequenceTest, BadTripletsCsvIsAnError) {
  WriteSequence();
  WriteText("seq/triplets.csv", "target,prev,next\nf1,f0,f9\n");
  Sequence sequence;
  std::string error;
  EXPECT_FALSE(LoadSequence(root_, &sequence, &error));
  EXPECT_TRUE(Contains(error, "triplets.csv:2: column 'next'"));
  EXPECT_TRUE(Contains(error, "'f9'"));
}

TEST_F(SequenceTest, MissingImage) {
  WriteSequence();
  std::filesystem::remove(root_ + "/images/f2.png");
  const Sequence sequence = Load();
  Image image;
  std::string error;
  EXPECT_FALSE(LoadImage(sequence, "f2", &image, &error));
  EXPECT_TRUE(Contains(error, root_ + "/images/f2.png"));
}

TEST_F(SequenceTest, ImageSizeDiffersFromSonarJson) {
  WriteSequence();
  std::string error;
  ASSERT_TRUE(WritePngImage(root_ + "/images/f2.png", Image(6, 5), 16, &error))
      << error;
  const Sequence sequence = Load();
  Image image;
  EXPECT_FALSE(LoadImage(sequence, "f2", &image, &error));
  EXPECT_TRUE(Contains(error, root_ + "/images/f2.png: image is 6 x 5"));
  EXPECT_TRUE(Contains(error, "sonar.json says 6 x 4"));
  EXPECT_TRUE(IsOneLine(error));
}

TEST_F(SequenceTest, MaskSizeDiffersFromSonarJson) {
  WriteSequence();
  std::string error;
  ASSERT_TRUE(WritePngMask(root_ + "/masks/f2.png", Mask(2, 2, 1), &error))
      << error;
  const Sequence sequence = Load();
  Mask mask;
  EXPECT_FALSE(LoadMask(sequence, "f2", TestImage(), &mask, &error));
  EXPECT_TRUE(Contains(error, root_ + "/masks/f2.png"));
  EXPECT_TRUE(Contains(error, "expected 6 x 4"));
}

TEST_F(SequenceTest, MalformedElevationIsAnError) {
  WriteSequence();
  WriteText("seq/elevation/f2.npy", "not numpy");
  const Sequence sequence = Load();
  Image elevation;
  bool present = true;
  std::string error;
  EXPECT_FALSE(
      LoadGroundTruthElevation(sequence, "f2", &elevation, &present, &error));
  EXPECT_TRUE(Contains(error, root_ + "/elevation/f2.npy"));
}

TEST_F(SequenceTest, ElevationShapeDiffersFromSonarJson) {
  WriteSequence();
  std::string error;
  Image wrong(4, 6);
  ASSERT_TRUE(WriteFrame(root_, "f2", wrong, nullptr, &wrong, &error)) << error;
  const Sequence sequence = Load();
  Image elevation;
  bool present = false;
  EXPECT_FALSE(
      LoadGroundTruthElevation(sequence, "f2", &elevation, &present, &error));
  EXPECT_TRUE(Contains(error, "key 'shape': (4, 6), expected (6, 4)"));
}

TEST_F(SequenceTest, WriteFrameChecksSizesAndName) {
  std::string error;
  const Image image = TestImage();
  const Mask short_mask(1, 3, 1);
  EXPECT_FALSE(WriteFrame(root_, "f0", image, &short_mask, nullptr, &error));
  EXPECT_TRUE(Contains(error, "masks/f0.png"));
  const Image wrong(2, 2);
  EXPECT_FALSE(WriteFrame(root_, "f0", image, nullptr, &wrong, &error));
  EXPECT_TRUE(Contains(error, "elevation/f0.npy"));
  EXPECT_FALSE(WriteFrame(root_, "../f0", image, nullptr, nullptr, &error));
  EXPECT_TRUE(Contains(error, "'../f0'"));
  EXPECT_FALSE(std::filesystem::exists(Path("f0.png")));
}

TEST_F(SequenceTest, WriteMetadataRefusesInvalidSonar) {
  sonar_.azimuth_fov_deg = 200.0;
  std::string error;
  EXPECT_FALSE(WriteSequenceMetadata(root_, sonar_, frames_, {}, &error));
  EXPECT_TRUE(Contains(error, "sonar.json: key 'azimuth_fov_deg': value 200"));
  EXPECT_FALSE(std::filesystem::exists(root_ + "/sonar.json"));
}

}  // namespace
}  // namespace fls3d

namespace fls3d {
namespace {

TEST_F(SequenceTest, RewritingWithoutTripletsDropsAStaleTripletsCsv) {
  WriteSequence({{"f1", "f0", "f3"}});
  ASSERT_EQ(Load().triplets.size(), 1u);
  EXPECT_EQ(Load().triplets[0].next, "f3");
  WriteSequence();  // default triplets now: (f1, f0, f2) and (f2, f1, f3)
  const Sequence sequence = Load();
  EXPECT_FALSE(std::filesystem::exists(root_ + "/triplets.csv"));
  ASSERT_EQ(sequence.triplets.size(), 2u);
  EXPECT_EQ(sequence.triplets[0].next, "f2");
}

}  // namespace
}  // namespace fls3d
