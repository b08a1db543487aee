#include "label/shard.h"

#include <gtest/gtest.h>

#include <vector>

namespace fls3d {
namespace {

TEST(ShardTest, ParsesAndPartitionsTheTripletsExactlyOnce) {
  std::string error;
  std::vector<int> owners(23, 0);
  for (int i = 0; i < 4; ++i) {
    Shard shard;
    ASSERT_TRUE(ParseShard(std::to_string(i) + "/4", &shard, &error)) << error;
    EXPECT_EQ(shard.ToString(), std::to_string(i) + "/4");
    int share = 0;
    for (int t = 0; t < 23; ++t) {
      if (shard.Contains(t)) ++owners[t], ++share;
    }
    EXPECT_GE(share, 5);
    EXPECT_LE(share, 6);
  }
  for (int t = 0; t < 23; ++t) EXPECT_EQ(owners[t], 1) << t;
}

TEST(ShardTest, EmptyMeansEverything) {
  Shard shard{3, 5};
  std::string error;
  ASSERT_TRUE(ParseShard("", &shard, &error));
  EXPECT_EQ(shard.count, 1);
  EXPECT_TRUE(shard.Contains(0) && shard.Contains(17));
}

TEST(ShardTest, RejectsBadTextWithOneClearMessage) {
  for (const char* text : {"3/2", "2/2", "-1/2", "1/0", "1", "a/2", "1/2/3",
                           "1/", "/2", " 1/2", "1.0/2"}) {
    Shard shard;
    std::string error;
    EXPECT_FALSE(ParseShard(text, &shard, &error)) << text;
    EXPECT_NE(error.find(std::string("'") + text + "'"), std::string::npos)
        << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
  std::string error;
  Shard shard;
  ParseShard("3/2", &shard, &error);
  EXPECT_NE(error.find("shard index 3 must be in [0, 2)"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace fls3d
