#include "io/triplets_csv.h"

#include <gtest/gtest.h>

#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

std::vector<FramePose> Frames(const std::vector<std::string>& names) {
  std::vector<FramePose> frames;
  for (const std::string& name : names) frames.push_back(FramePose{name, {}});
  return frames;
}

class TripletsCsvTest : public TempDirTest {
 protected:
  std::string ReadError(const std::string& text) {
    const std::string path = WriteText("triplets.csv", text);
    std::vector<Triplet> triplets;
    std::string error;
    if (ReadTripletsCsv(path, Frames({"a", "b", "c", "d"}), &triplets,
                        &error)) {
      return "";
    }
    EXPECT_TRUE(Contains(error, path));
    EXPECT_TRUE(IsOneLine(error));
    return error;
  }
};

TEST(DefaultTripletsTest, EveryFrameWithTwoNeighbours) {
  const std::vector<Triplet> triplets =
      DefaultTriplets(Frames({"a", "b", "c", "d"}));
  ASSERT_EQ(triplets.size(), 2u);
  EXPECT_EQ(triplets[0].target, "b");
  EXPECT_EQ(triplets[0].prev, "a");
  EXPECT_EQ(triplets[0].next, "c");
  EXPECT_EQ(triplets[1].target, "c");
  EXPECT_EQ(triplets[1].prev, "b");
  EXPECT_EQ(triplets[1].next, "d");
}

TEST(DefaultTripletsTest, FewerThanThreeFramesGiveNone) {
  EXPECT_TRUE(DefaultTriplets(Frames({})).empty());
  EXPECT_TRUE(DefaultTriplets(Frames({"a", "b"})).empty());
  EXPECT_EQ(DefaultTriplets(Frames({"a", "b", "c"})).size(), 1u);
}

TEST_F(TripletsCsvTest, RoundTrips) {
  const std::vector<Triplet> triplets = {{"b", "a", "d"}, {"c", "d", "a"}};
  const std::string path = Path("triplets.csv");
  std::string error;
  ASSERT_TRUE(WriteTripletsCsv(path, triplets, &error)) << error;
  EXPECT_EQ(ReadText(path), "target,prev,next\nb,a,d\nc,d,a\n");
  std::vector<Triplet> read;
  ASSERT_TRUE(
      ReadTripletsCsv(path, Frames({"a", "b", "c", "d"}), &read, &error))
      << error;
  ASSERT_EQ(read.size(), 2u);
  for (size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].target, triplets[i].target);
    EXPECT_EQ(read[i].prev, triplets[i].prev);
    EXPECT_EQ(read[i].next, triplets[i].next);
  }
}

TEST_F(TripletsCsvTest, ToleratesCrlfAndColumnOrder) {
  EXPECT_EQ(ReadError("next,target,prev\r\nc,b,a\r\n\r\n"), "");
}

TEST_F(TripletsCsvTest, HeaderOnlyMeansNoTriplets) {
  const std::string path = WriteText("triplets.csv", "target,prev,next\n");
  std::vector<Triplet> triplets(1);
  std::string error;
  ASSERT_TRUE(ReadTripletsCsv(path, Frames({"a"}), &triplets, &error)) << error;
  EXPECT_TRUE(triplets.empty());
}

TEST_F(TripletsCsvTest, MissingFile) {
  const std::string path = Path("triplets.csv");
  std::vector<Triplet> triplets;
  std::string error;
  EXPECT_FALSE(ReadTripletsCsv(path, Frames({"a"}), &triplets, &error));
  EXPECT_TRUE(Contains(error, path));
}

TEST_F(TripletsCsvTest, MissingHeaderColumn) {
  EXPECT_TRUE(Contains(ReadError("target,prev\nb,a\n"),
                       "triplets.csv:1: header is missing column 'next'"));
}

TEST_F(TripletsCsvTest, WrongFieldCount) {
  EXPECT_TRUE(Contains(ReadError("target,prev,next\nb,a,c\nc,b\n"),
                       "triplets.csv:3: expected 3 fields"));
}

TEST_F(TripletsCsvTest, UnknownFrame) {
  EXPECT_TRUE(Contains(ReadError("target,prev,next\nb,a,c\nc,b,zz\n"),
                       "triplets.csv:3: column 'next': unknown frame 'zz'"));
  EXPECT_TRUE(Contains(ReadError("target,prev,next\nq,a,c\n"),
                       "triplets.csv:2: column 'target': unknown frame 'q'"));
}

TEST_F(TripletsCsvTest, DuplicateTarget) {
  const std::string error =
      ReadError("target,prev,next\nb,a,c\nc,b,d\nb,c,d\n");
  EXPECT_TRUE(Contains(error, "triplets.csv:4: column 'target'"));
  EXPECT_TRUE(Contains(error, "duplicate target 'b' (first on line 2)"));
}

TEST_F(TripletsCsvTest, SourceEqualToTarget) {
  EXPECT_TRUE(Contains(ReadError("target,prev,next\nb,b,c\n"),
                       "triplets.csv:2: column 'prev': frame 'b' is the "
                       "target itself"));
}

}  // namespace
}  // namespace fls3d
