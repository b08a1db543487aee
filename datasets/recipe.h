// Dataset recipes (datasets/recipes/*.json, documented in datasets/README.md):
// everything that determines a simulated sequence, so that a recipe and a
// seed reproduce it byte for byte. Parsed with nlohmann-json; unknown keys
// are errors (they are almost always typos), and every error names the file
// and the key path, e.g. "wx.json: terrain.relief_m = -1 must be in [0, 10]".
#ifndef FLS3D_DATASETS_RECIPE_H_
#define FLS3D_DATASETS_RECIPE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "datasets/albedo.h"
#include "datasets/motion_sampler.h"
#include "datasets/mount.h"
#include "datasets/sensor_noise.h"
#include "datasets/sonar_renderer.h"
#include "datasets/terrain.h"
#include "solver/sonar_model.h"

namespace fls3d {

// The most triplets one split may have (in the recipe or from --triplets):
// 100000 triplets are 300000 frames, 100 times Table I (issue 21, case 7).
constexpr int kMaxTriplets = 100000;

// Objects scattered over each terrain (static: every frame sees the same).
struct ObjectOptions {
  double per_100m2 = 0.0;  // mean number of objects per 100 m² of terrain
  std::vector<std::string> kinds = {"box", "cylinder", "rock"};
  double min_size_m = 0.1;    // object size (box side, cylinder diameter,
  double max_size_m = 0.4;    //   rock diameter) uniform in [min, max] [m]
  double reflectivity = 0.8;  // μ of the objects

  bool Check(std::string* error) const;
};

struct SplitSpec {
  std::string name;                     // "train", "val" or "test"
  int triplets = 0;                     // default size
  int table1_triplets = 0;              // size with --scale table1
  std::vector<uint64_t> terrain_seeds;  // one terrain per seed
};

struct Recipe {
  std::string source;  // file name, for messages
  std::string name;    // e.g. "wx"
  std::string description;
  uint64_t seed = 1;    // poses, motions and noise (terrains: their seeds)
  SonarGeometry sonar;  // "sonar": a full sonar.json object (optional)
  Mount mount;          // "mount": height_m + tilt_deg, or fill (auto)
  TerrainOptions terrain;
  AlbedoOptions albedo;
  ObjectOptions objects;
  RendererOptions renderer;
  SensorNoiseOptions noise;
  double mask_threshold = 0.01;     // masks/: noise-free intensity > threshold
  double pose_margin_m = 4.0;       // sonar positions keep this far from edges
  std::vector<MotionSpec> motions;  // triplet i uses motions[i % size]
  std::vector<SplitSpec> splits;
  int preview_width_px = 256;            // preview/NAME.png width; 0 = none
  bool ground_truth_for_sources = true;  // false: GT files for targets only

  const SplitSpec* FindSplit(const std::string& name) const;
  bool Check(std::string* error) const;
};

// Parses recipe JSON; `source_name` prefixes every error.
bool ParseRecipe(const std::string& text, const std::string& source_name,
                 Recipe* recipe, std::string* error);
bool ReadRecipe(const std::string& path, Recipe* recipe, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_DATASETS_RECIPE_H_
