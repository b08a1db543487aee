#include "label/label_merge.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "label/label_outputs.h"
#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class LabelMergeTest : public TempDirTest {
 protected:
  // A shard folder as `fls3d label --shard index/count` leaves it, with
  // `frames` recorded of the `total` it owns.
  std::string Shard(const std::string& name, int index, int count,
                    const std::vector<int>& frames, int total,
                    const std::string& dataset = "/data/seq") {
    const std::string folder = Path(name);
    std::filesystem::create_directories(folder);
    std::vector<LabelRecord> rows;
    for (int f : frames) {
      LabelRecord r;
      r.index = f;
      r.frame = "f" + std::to_string(f);
      r.status = kLabelOk;
      r.elevation = r.frame + ".elevation.npy";
      rows.push_back(r);
    }
    EXPECT_TRUE(
        WriteLabelManifest(folder + "/" + kLabelManifestName, rows, nullptr));
    LabelRunInfo info;
    info.dataset = dataset;
    info.shard_index = index;
    info.shard_count = count;
    info.num_frames = total;
    info.num_finished = static_cast<int>(frames.size());
    EXPECT_TRUE(WriteLabelRunInfo(folder, info, nullptr));
    return folder;
  }
};

TEST_F(LabelMergeTest, MergesInTripletOrderWithPathsIntoTheShards) {
  const std::string a = Shard("a", 0, 2, {0, 2, 4}, 3);
  const std::string b = Shard("b", 1, 2, {1, 3}, 2);
  std::vector<LabelRecord> merged;
  std::string error;
  ASSERT_TRUE(MergeLabelShards({b, a}, Path("m"), &merged, &error)) << error;
  ASSERT_EQ(merged.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(merged[i].index, i);
  EXPECT_EQ(merged[1].elevation, "../b/f1.elevation.npy");
  std::vector<LabelRecord> read;
  ASSERT_TRUE(ReadLabelManifest(Path("m/manifest.csv"), &read, &error));
  EXPECT_EQ(read.size(), 5u);
}

// Issue 21, case 3: merging into one of the shards would overwrite that
// shard's own manifest.
TEST_F(LabelMergeTest, RefusesAnOutputThatIsOneOfTheShards) {
  const std::string a = Shard("a", 0, 2, {0}, 1);
  const std::string b = Shard("b", 1, 2, {1}, 1);
  const std::string manifest = ReadText(a + "/" + kLabelManifestName);
  std::string error;
  EXPECT_FALSE(MergeLabelShards({a, b}, a, nullptr, &error));
  EXPECT_TRUE(Contains(error, "is shard folder")) << error;
  // Spelled differently, still the same folder.
  EXPECT_FALSE(MergeLabelShards({a, b}, Path("b/../a/"), nullptr, &error));
  EXPECT_EQ(ReadText(a + "/" + kLabelManifestName), manifest);
  EXPECT_TRUE(MergeLabelShards({a, b}, Path("m"), nullptr, &error)) << error;
}

TEST_F(LabelMergeTest, RefusesIncompleteDuplicateOrForeignShards) {
  const std::string a = Shard("a", 0, 2, {0, 2}, 2);
  std::string error;
  EXPECT_FALSE(MergeLabelShards({a, Shard("b", 1, 2, {1}, 2)}, Path("m"),
                                nullptr, &error));
  EXPECT_TRUE(Contains(error, "shard 1/2 is incomplete (1 of 2 frames"));
  EXPECT_FALSE(MergeLabelShards({a, Shard("c", 0, 2, {1, 3}, 2)}, Path("m"),
                                nullptr, &error));
  EXPECT_TRUE(Contains(error, "are both shard 0/2"));
  EXPECT_FALSE(MergeLabelShards({a, Shard("d", 1, 3, {1, 3}, 2)}, Path("m"),
                                nullptr, &error));
  EXPECT_TRUE(Contains(error, "field 'shard.count' is 3"));
  EXPECT_FALSE(MergeLabelShards({a, Shard("e", 1, 2, {1, 3}, 2, "/other")},
                                Path("m"), nullptr, &error));
  EXPECT_TRUE(Contains(error, "field 'dataset' is /other"));
  EXPECT_FALSE(MergeLabelShards({a, Shard("f", 1, 2, {1, 2}, 2)}, Path("m"),
                                nullptr, &error));
  EXPECT_TRUE(Contains(error, "frame 'f2' is in both"));
  EXPECT_FALSE(
      MergeLabelShards({a, Path("nothing")}, Path("m"), nullptr, &error));
  EXPECT_TRUE(Contains(error, "label_run.json"));
  EXPECT_FALSE(std::filesystem::exists(Path("m")));
}

}  // namespace
}  // namespace fls3d
