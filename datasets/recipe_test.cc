#include "datasets/recipe.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"

namespace fls3d {
namespace {

std::string RecipePath(const std::string& name) {
  return std::string(FLS3D_SOURCE_DIR) + "/datasets/recipes/" + name + ".json";
}

TEST(RecipeTest, EveryShippedRecipeParsesWithTableOneSizes) {
  for (const char* name :
       {"tx", "ty", "tz", "wx", "wy", "wz", "mixed", "sample"}) {
    Recipe recipe;
    std::string error;
    ASSERT_TRUE(ReadRecipe(RecipePath(name), &recipe, &error)) << error;
    EXPECT_EQ(recipe.name, name);
    if (std::string(name) == "sample") continue;
    ASSERT_EQ(recipe.splits.size(), 3u);
    EXPECT_EQ(recipe.FindSplit("train")->terrain_seeds.size(), 2u);
    EXPECT_EQ(recipe.FindSplit("val")->terrain_seeds.size(), 3u);
    EXPECT_EQ(recipe.FindSplit("test")->terrain_seeds.size(), 3u);
    EXPECT_EQ(recipe.FindSplit("train")->table1_triplets, 3000);
    EXPECT_EQ(recipe.FindSplit("val")->table1_triplets, 1500);
    EXPECT_EQ(recipe.FindSplit("test")->table1_triplets, 1500);
    EXPECT_EQ(recipe.FindSplit("test")->triplets, 20);
    // Splits never share a terrain.
    for (uint64_t a : recipe.FindSplit("train")->terrain_seeds) {
      for (const char* other : {"val", "test"}) {
        for (uint64_t b : recipe.FindSplit(other)->terrain_seeds)
          EXPECT_NE(a, b);
      }
    }
    // The auto mount makes the flat seabed fill the aperture over the range.
    EXPECT_NEAR(FlatSeabedElevation(recipe.mount, recipe.sonar.range_min_m),
                DegToRad(7.0), 1e-9);
    EXPECT_NEAR(FlatSeabedElevation(recipe.mount, recipe.sonar.range_max_m),
                DegToRad(-7.0), 1e-9);
  }
  // Table I's ranges.
  Recipe wx, tz, wy;
  std::string error;
  ASSERT_TRUE(ReadRecipe(RecipePath("wx"), &wx, &error));
  ASSERT_TRUE(ReadRecipe(RecipePath("tz"), &tz, &error));
  ASSERT_TRUE(ReadRecipe(RecipePath("wy"), &wy, &error));
  EXPECT_EQ(wx.motions[0].ranges[3][0], 5.0);
  EXPECT_EQ(wx.motions[0].ranges[3][1], 10.0);
  EXPECT_EQ(wy.motions[0].ranges[4][1], 4.0);
  EXPECT_EQ(tz.motions[0].ranges[2][0], 0.08);
  EXPECT_EQ(tz.motions[0].ranges[0][1], 0.0);
}

// Parses the shipped wx recipe with one edit; returns the error.
std::string ErrorAfterEdit(const std::function<void(nlohmann::json*)>& edit) {
  std::string text, error;
  EXPECT_TRUE(ReadFileToString(RecipePath("wx"), &text, &error)) << error;
  nlohmann::json j = nlohmann::json::parse(text);
  edit(&j);
  Recipe recipe;
  EXPECT_FALSE(ParseRecipe(j.dump(), "bad.json", &recipe, &error));
  return error;
}

TEST(RecipeTest, BadRecipesGiveErrorsNamingFileAndKey) {
  struct Case {
    std::function<void(nlohmann::json*)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json* j) { (*j)["terrain"]["relief_m"] = -1.0; },
       "bad.json: terrain.relief_m = -1"},
      {[](nlohmann::json* j) { (*j)["terrain"]["relief_m"] = "high"; },
       "bad.json: terrain.relief_m must be a number"},
      {[](nlohmann::json* j) { (*j)["terain"] = nlohmann::json::object(); },
       "bad.json: terain is not a known key"},
      // A key with a line break stays on one line (fuzz/recipe_fuzzer.cc).
      {[](nlohmann::json* j) { (*j)["albedo"]["de\nnum_beams"] = 32; },
       "bad.json: albedo.de\\nnum_beams is not a known key"},
      {[](nlohmann::json* j) { (*j)["name"] = 7; },
       "bad.json: name must be a string"},
      {[](nlohmann::json* j) { (*j)["renderer"]["elevation_rays"] = 1; },
       "bad.json: renderer.elevation_rays = 1"},
      {[](nlohmann::json* j) {
         (*j)["motions"][0]["wx_deg"] = {10, 5};
       },
       "bad.json: motions[0].wx_deg = [10, 5]"},
      {[](nlohmann::json* j) { (*j)["motions"][0]["wx_deg"] = 7; },
       "bad.json: motions[0].wx_deg must be [lo, hi]"},
      {[](nlohmann::json* j) { j->erase("motions"); },
       "bad.json: motions is missing"},
      {[](nlohmann::json* j) { (*j)["splits"]["test"].erase("terrain_seeds"); },
       "bad.json: splits.test.terrain_seeds is missing"},
      {[](nlohmann::json* j) { (*j)["splits"]["test"]["triplets"] = 0; },
       "bad.json: splits.test.triplets = 0 must be in [1, 100000]"},
      // Issue 21, case 7: sizes that drive allocations are bounded.
      {[](nlohmann::json* j) { (*j)["splits"]["test"]["triplets"] = 1000000; },
       "bad.json: splits.test.triplets = 1e+06 must be in [1, 100000]"},
      {[](nlohmann::json* j) {
         (*j)["sonar"] = {
             {"range_min_m", 2.0},      {"range_max_m", 3.536},
             {"num_range_bins", 1e9},   {"num_beams", 32},
             {"azimuth_fov_deg", 30.0}, {"elevation_aperture_deg", 14.0}};
       },
       "bad.json: sonar: key 'num_range_bins': value 1000000000 must be in "
       "[2, 16384]"},
      {[](nlohmann::json* j) { (*j)["terrain"]["cell_m"] = 0.001; },
       "bad.json: terrain.extent_m / cell_m = 24000 must be <= 5000"},
      {[](nlohmann::json* j) {
         (*j)["mount"] = {{"height_m", 1.0}};
       },
       "bad.json: mount.tilt_deg is missing"},
      {[](nlohmann::json* j) {
         (*j)["sonar"] = {{"num_beams", 32}};
       },
       "bad.json: sonar"},
      {[](nlohmann::json* j) { (*j)["noise"]["speckle_looks"] = -2; },
       "bad.json: noise.speckle_looks = -2"},
      {[](nlohmann::json* j) { (*j)["noise"]["gain_jitter"] = 2; },
       "bad.json: noise.gain_jitter = 2"},
      {[](nlohmann::json* j) { (*j)["noise"]["tvg_jitter"] = -1; },
       "bad.json: noise.tvg_jitter = -1"},
      {[](nlohmann::json* j) {
         (*j)["renderer"]["vertical_beam_sigma_deg"] = -3;
       },
       "bad.json: renderer.vertical_beam_sigma_deg = -3"},
      {[](nlohmann::json* j) { (*j)["objects"]["kinds"] = {"pyramid"}; },
       "bad.json: objects.kinds: \"pyramid\""},
      {[](nlohmann::json* j) { (*j)["output"]["ground_truth"] = "some"; },
       "bad.json: output.ground_truth"},
  };
  for (const Case& c : cases) {
    const std::string error = ErrorAfterEdit(c.edit);
    EXPECT_EQ(error.rfind(c.expected, 0), 0u) << "got: " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;  // one line
  }
  Recipe recipe;
  std::string error;
  EXPECT_FALSE(ParseRecipe("{\"name\": ", "cut.json", &recipe, &error));
  EXPECT_EQ(error.rfind("cut.json: invalid JSON", 0), 0u) << error;
  EXPECT_FALSE(ReadRecipe("/nonexistent/r.json", &recipe, &error));
  EXPECT_NE(error.find("/nonexistent/r.json"), std::string::npos) << error;
}

}  // namespace
}  // namespace fls3d
