#include "solver/unknown_index.h"

#include <gtest/gtest.h>

#include "solver/frame_verdict.h"

namespace fls3d {
namespace {

TEST(UnknownIndexTest, MapsPixelsToUnknownsAndBack) {
  UnknownIndex index(3, 4);
  EXPECT_EQ(index.size(), 12u);
  EXPECT_EQ(index.num_unknowns(), 0);
  EXPECT_EQ(index.Add(5), 0);   // row 1, col 1
  EXPECT_EQ(index.Add(11), 1);  // row 2, col 3
  EXPECT_EQ(index.num_unknowns(), 2);
  EXPECT_EQ(index[5], 0);
  EXPECT_EQ(index.at(2, 3), 1);
  EXPECT_EQ(index[0], UnknownIndex::kNotSolved);
  EXPECT_EQ(index.pixel(1), 11u);
  EXPECT_EQ(index.row(1), 2);
  EXPECT_EQ(index.col(1), 3);
  EXPECT_EQ(index.row(0), 1);
  EXPECT_EQ(index.col(0), 1);
}

TEST(UnknownIndexDeathTest, APixelIsAddedOnce) {
  UnknownIndex index(2, 2);
  index.Add(3);
  EXPECT_DEATH(index.Add(3), "pixel 3");
  EXPECT_DEATH(index.Add(4), "");
}

TEST(FrameVerdictTest, NamesRoundTrip) {
  for (FrameVerdict v :
       {FrameVerdict::kDegenerate, FrameVerdict::kWeak,
        FrameVerdict::kEffective, FrameVerdict::kUnexplained}) {
    FrameVerdict parsed = FrameVerdict::kDegenerate;
    std::string error;
    ASSERT_TRUE(FrameVerdictFromString(ToString(v), &parsed, &error)) << error;
    EXPECT_EQ(parsed, v);
  }
  FrameVerdict parsed;
  std::string error;
  EXPECT_FALSE(FrameVerdictFromString("fine", &parsed, &error));
  EXPECT_NE(error.find("'fine'"), std::string::npos) << error;
}

}  // namespace
}  // namespace fls3d
