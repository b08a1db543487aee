#include "datasets/recipe.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "io/atomic_file.h"
#include "io/excerpt.h"
#include "io/sonar_json.h"
#include "util/check_error.h"

namespace fls3d {
namespace {

using check::Num;

using Json = nlohmann::json;

// Reads the keys of one JSON object, remembering which it used so that the
// rest can be reported as unknown. Errors are "source: path.key ...".
class ObjectReader {
 public:
  ObjectReader(const Json& object, std::string source, std::string path,
               std::string* error)
      : object_(object),
        source_(std::move(source)),
        path_(std::move(path)),
        error_(error) {}

  std::string Key(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  bool Fail(const std::string& key, const std::string& message) {
    *error_ = source_ + ": " + Key(key) + " " + message;
    return false;
  }
  // A failed Check() of a section: its message starts with the field name.
  bool FailSection(const std::string& message) {
    *error_ = source_ + ": " + (path_.empty() ? "" : path_ + ".") + message;
    return false;
  }
  const Json* Find(const std::string& key) {
    used_.insert(key);
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  bool Number(const std::string& key, double* value) {
    const Json* v = Find(key);
    if (v == nullptr) return true;
    if (!v->is_number()) return Fail(key, "must be a number");
    *value = v->get<double>();
    if (!std::isfinite(*value)) return Fail(key, "must be finite");
    return true;
  }
  bool Int(const std::string& key, int* value) {
    const Json* v = Find(key);
    if (v == nullptr) return true;
    if (!v->is_number_integer()) return Fail(key, "must be an integer");
    const int64_t x = v->get<int64_t>();
    if (x < -1000000000 || x > 1000000000) return Fail(key, "is out of range");
    *value = static_cast<int>(x);
    return true;
  }
  bool Seed(const std::string& key, uint64_t* value) {
    const Json* v = Find(key);
    if (v == nullptr) return true;
    if (!v->is_number_integer() || v->get<int64_t>() < 0) {
      return Fail(key, "must be a non-negative integer");
    }
    *value = v->get<uint64_t>();
    return true;
  }
  bool String(const std::string& key, std::string* value) {
    const Json* v = Find(key);
    if (v == nullptr) return true;
    if (!v->is_string()) return Fail(key, "must be a string");
    *value = v->get<std::string>();
    return true;
  }
  bool Bool(const std::string& key, bool* value) {
    const Json* v = Find(key);
    if (v == nullptr) return true;
    if (!v->is_boolean()) return Fail(key, "must be true or false");
    *value = v->get<bool>();
    return true;
  }
  bool Range(const std::string& key, std::array<double, 2>* range) {
    const Json* v = Find(key);
    if (v == nullptr) return true;
    if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number() ||
        !(*v)[1].is_number()) {
      return Fail(key, "must be [lo, hi] (two numbers)");
    }
    *range = {(*v)[0].get<double>(), (*v)[1].get<double>()};
    return true;
  }
  // A nested object (absent = defaults).
  bool Object(const std::string& key, const Json** value) {
    const Json* v = Find(key);
    *value = v;
    if (v != nullptr && !v->is_object()) return Fail(key, "must be an object");
    return true;
  }
  bool Finish() {
    for (auto it = object_.begin(); it != object_.end(); ++it) {
      if (used_.count(it.key()) == 0) {
        return Fail(Excerpt(it.key()), "is not a known key (typo?)");
      }
    }
    return true;
  }
  const std::string& source() const { return source_; }
  std::string* error() const { return error_; }

 private:
  const Json& object_;
  std::string source_;
  std::string path_;
  std::string* error_;
  std::set<std::string> used_;
};

const Json& EmptyObject() {
  static const Json empty = Json::object();
  return empty;
}

bool ParseMount(const Json* json, ObjectReader& parent, Recipe* recipe) {
  const Json& j = json != nullptr ? *json : EmptyObject();
  ObjectReader r(j, parent.source(), parent.Key("mount"), parent.error());
  double fill = 1.0;
  double height = -1.0, tilt = -1000.0;
  if (!r.Number("fill", &fill) || !r.Number("height_m", &height) ||
      !r.Number("tilt_deg", &tilt) || !r.Finish()) {
    return false;
  }
  const bool has_height = j.contains("height_m"),
             has_tilt = j.contains("tilt_deg");
  if (has_height != has_tilt) {
    return r.Fail(has_height ? "tilt_deg" : "height_m",
                  "is missing: give both height_m and tilt_deg, or neither "
                  "(then fill chooses them)");
  }
  if (has_height) {
    if (j.contains("fill"))
      return r.Fail("fill", "cannot be combined with height_m");
    recipe->mount.height_m = height;
    recipe->mount.tilt_deg = tilt;
  } else {
    if (!(fill > 0.0 && fill <= 1.0)) {
      return r.Fail("fill", "= " + Num(fill) + " must be in (0, 1]");
    }
    recipe->mount = FitMount(recipe->sonar, fill);
  }
  std::string message;
  if (!recipe->mount.Check(&message)) return r.FailSection(message);
  return true;
}

bool ParseTerrain(const Json& j, ObjectReader& parent, TerrainOptions* t) {
  ObjectReader r(j, parent.source(), parent.Key("terrain"), parent.error());
  if (!r.String("noise", &t->noise) || !r.Number("extent_m", &t->extent_m) ||
      !r.Number("cell_m", &t->cell_m) ||
      !r.Number("feature_size_m", &t->feature_size_m) ||
      !r.Number("relief_m", &t->relief_m) ||
      !r.Int("octaves", &t->octaves.octaves) ||
      !r.Number("lacunarity", &t->octaves.lacunarity) ||
      !r.Number("roughness", &t->octaves.gain) ||
      !r.Number("offset", &t->octaves.offset) || !r.Finish()) {
    return false;
  }
  std::string message;
  return t->Check(&message) || r.FailSection(message);
}

bool ParseAlbedo(const Json& j, ObjectReader& parent, AlbedoOptions* a) {
  ObjectReader r(j, parent.source(), parent.Key("albedo"), parent.error());
  if (!r.Number("mean", &a->mean) ||
      !r.Number("patch_size_m", &a->patch_size_m) ||
      !r.Number("patch_amplitude", &a->patch_amplitude) ||
      !r.Number("grain_size_m", &a->grain_size_m) ||
      !r.Number("grain_amplitude", &a->grain_amplitude) ||
      !r.Number("min", &a->min) || !r.Number("max", &a->max) || !r.Finish()) {
    return false;
  }
  std::string message;
  return a->Check(&message) || r.FailSection(message);
}

bool ParseObjects(const Json& j, ObjectReader& parent, ObjectOptions* o) {
  ObjectReader r(j, parent.source(), parent.Key("objects"), parent.error());
  if (!r.Number("per_100m2", &o->per_100m2) ||
      !r.Number("min_size_m", &o->min_size_m) ||
      !r.Number("max_size_m", &o->max_size_m) ||
      !r.Number("reflectivity", &o->reflectivity)) {
    return false;
  }
  if (const Json* kinds = r.Find("kinds")) {
    if (!kinds->is_array()) return r.Fail("kinds", "must be a list of strings");
    o->kinds.clear();
    for (const Json& k : *kinds) {
      if (!k.is_string()) return r.Fail("kinds", "must be a list of strings");
      o->kinds.push_back(k.get<std::string>());
    }
  }
  if (!r.Finish()) return false;
  std::string message;
  return o->Check(&message) || r.FailSection(message);
}

bool ParseRenderer(const Json& j, ObjectReader& parent, RendererOptions* o) {
  ObjectReader r(j, parent.source(), parent.Key("renderer"), parent.error());
  if (!r.Int("elevation_rays", &o->elevation_rays) ||
      !r.Int("azimuth_subsamples", &o->azimuth_subsamples) ||
      !r.Number("gain", &o->gain) ||
      !r.Number("lambert_exponent", &o->lambert_exponent) ||
      !r.Number("tvg_exponent", &o->tvg_exponent) ||
      !r.Number("absorption_db_per_m", &o->absorption_db_per_m) ||
      !r.Number("min_graze_deg", &o->min_graze_deg) ||
      !r.Number("vertical_beam_sigma_deg", &o->vertical_beam_sigma_deg) ||
      !r.Finish()) {
    return false;
  }
  std::string message;
  return o->Check(&message) || r.FailSection(message);
}

bool ParseNoise(const Json& j, ObjectReader& parent, SensorNoiseOptions* o) {
  ObjectReader r(j, parent.source(), parent.Key("noise"), parent.error());
  if (!r.Number("speckle_looks", &o->speckle_looks) ||
      !r.Number("gaussian_sigma", &o->gaussian_sigma) ||
      !r.Number("gain_jitter", &o->gain_jitter) ||
      !r.Number("tvg_jitter", &o->tvg_jitter) || !r.Finish()) {
    return false;
  }
  std::string message;
  return o->Check(&message) || r.FailSection(message);
}

bool ParseMotions(const Json* j, ObjectReader& parent,
                  std::vector<MotionSpec>* motions) {
  if (j == nullptr) return parent.Fail("motions", "is missing");
  if (!j->is_array() || j->empty()) {
    return parent.Fail("motions", "must be a non-empty list of objects");
  }
  motions->clear();
  for (size_t k = 0; k < j->size(); ++k) {
    const Json& item = (*j)[k];
    const std::string path = parent.Key("motions[" + std::to_string(k) + "]");
    if (!item.is_object()) {
      *parent.error() = parent.source() + ": " + path + " must be an object";
      return false;
    }
    ObjectReader r(item, parent.source(), path, parent.error());
    MotionSpec spec;
    for (int a = 0; a < 6; ++a) {
      if (!r.Range(MotionSpec::AxisNames()[a], &spec.ranges[a])) return false;
    }
    if (!r.String("combination", &spec.combination) || !r.Finish())
      return false;
    std::string message;
    if (!spec.Check(&message)) return r.FailSection(message);
    motions->push_back(spec);
  }
  return true;
}

bool ParseSplits(const Json* j, ObjectReader& parent,
                 std::vector<SplitSpec>* splits) {
  if (j == nullptr) return parent.Fail("splits", "is missing");
  ObjectReader r(*j, parent.source(), parent.Key("splits"), parent.error());
  splits->clear();
  for (const char* name : {"train", "val", "test"}) {
    const Json* s = nullptr;
    if (!r.Object(name, &s)) return false;
    if (s == nullptr) continue;
    ObjectReader sr(*s, r.source(), r.Key(name), r.error());
    SplitSpec split;
    split.name = name;
    if (!sr.Int("triplets", &split.triplets) ||
        !sr.Int("table1_triplets", &split.table1_triplets)) {
      return false;
    }
    if (const Json* seeds = sr.Find("terrain_seeds")) {
      if (!seeds->is_array() || seeds->empty()) {
        return sr.Fail("terrain_seeds", "must be a non-empty list of integers");
      }
      for (const Json& seed : *seeds) {
        if (!seed.is_number_integer() || seed.get<int64_t>() < 0) {
          return sr.Fail("terrain_seeds",
                         "must be a non-empty list of non-negative integers");
        }
        split.terrain_seeds.push_back(seed.get<uint64_t>());
      }
    } else {
      return sr.Fail("terrain_seeds", "is missing");
    }
    if (!sr.Finish()) return false;
    if (split.triplets < 1 || split.triplets > kMaxTriplets) {
      return sr.Fail("triplets",
                     "= " + Num(split.triplets) + " must be in [1, 100000]");
    }
    if (split.table1_triplets == 0) split.table1_triplets = split.triplets;
    if (split.table1_triplets < 1 || split.table1_triplets > kMaxTriplets) {
      return sr.Fail("table1_triplets", "= " + Num(split.table1_triplets) +
                                            " must be in [1, 100000]");
    }
    splits->push_back(split);
  }
  if (!r.Finish()) return false;
  if (splits->empty())
    return parent.Fail("splits", "must define train, val or test");
  return true;
}

}  // namespace

bool ObjectOptions::Check(std::string* error) const {
  std::ostringstream s;
  if (!(per_100m2 >= 0.0 && per_100m2 <= 1000.0)) {
    s << "per_100m2 = " << per_100m2 << " must be in [0, 1000]";
  } else if (!(min_size_m > 0.0 && min_size_m <= max_size_m &&
               max_size_m <= 5.0)) {
    s << "min_size_m = " << min_size_m << ", max_size_m = " << max_size_m
      << " must satisfy 0 < min <= max <= 5";
  } else if (!(reflectivity >= 0.0 && reflectivity <= 1.0)) {
    s << "reflectivity = " << reflectivity << " must be in [0, 1]";
  } else if (kinds.empty() && per_100m2 > 0.0) {
    s << "kinds must not be empty when per_100m2 > 0";
  } else {
    for (const std::string& k : kinds) {
      if (k != "box" && k != "cylinder" && k != "rock") {
        s << "kinds: \"" << k << "\" must be \"box\", \"cylinder\" or \"rock\"";
        break;
      }
    }
    if (s.str().empty()) return true;
  }
  if (error != nullptr) *error = s.str();
  return false;
}

const SplitSpec* Recipe::FindSplit(const std::string& split_name) const {
  for (const SplitSpec& s : splits) {
    if (s.name == split_name) return &s;
  }
  return nullptr;
}

bool Recipe::Check(std::string* error) const {
  std::string message;
  auto fail = [&](const std::string& section) {
    if (error != nullptr) *error = source + ": " + section + message;
    return false;
  };
  if (!sonar.Check(&message)) return fail("sonar.");
  if (!mount.Check(&message)) return fail("mount.");
  if (!terrain.Check(&message)) return fail("terrain.");
  if (!albedo.Check(&message)) return fail("albedo.");
  if (!objects.Check(&message)) return fail("objects.");
  if (!renderer.Check(&message)) return fail("renderer.");
  if (!noise.Check(&message)) return fail("noise.");
  if (!(mask_threshold >= 0.0 && mask_threshold < 1.0)) {
    message = "mask_threshold = " + Num(mask_threshold) + " must be in [0, 1)";
    return fail("");
  }
  if (!(pose_margin_m >= 0.0 && 2.0 * pose_margin_m < terrain.extent_m)) {
    message = "pose_margin_m = " + Num(pose_margin_m) +
              " must be in [0, terrain.extent_m / 2)";
    return fail("");
  }
  if (preview_width_px < 0 || preview_width_px > 4096) {
    message =
        "preview_width_px = " + Num(preview_width_px) + " must be in [0, 4096]";
    return fail("output.");
  }
  if (motions.empty()) {
    message = "motions must not be empty";
    return fail("");
  }
  for (size_t k = 0; k < motions.size(); ++k) {
    if (!motions[k].Check(&message)) {
      return fail("motions[" + std::to_string(k) + "].");
    }
  }
  if (splits.empty()) {
    message = "splits must not be empty";
    return fail("");
  }
  return true;
}

namespace {

bool ParseRecipeText(const std::string& text, const std::string& source_name,
                     Recipe* recipe, std::string* error) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::exception& e) {
    *error = source_name + ": invalid JSON: " + e.what();
    return false;
  }
  if (!root.is_object()) {
    *error = source_name + ": expected a JSON object";
    return false;
  }
  Recipe result;
  result.source = source_name;
  ObjectReader r(root, source_name, "", error);
  if (!r.String("name", &result.name) ||
      !r.String("description", &result.description) ||
      !r.Seed("seed", &result.seed) ||
      !r.Number("mask_threshold", &result.mask_threshold) ||
      !r.Number("pose_margin_m", &result.pose_margin_m)) {
    return false;
  }
  if (result.name.empty()) return r.Fail("name", "is missing or empty");
  const Json* sonar = nullptr;
  if (!r.Object("sonar", &sonar)) return false;
  if (sonar != nullptr &&
      !ParseSonarJson(sonar->dump(), source_name + ": sonar", &result.sonar,
                      error)) {
    return false;
  }
  const Json *mount = nullptr, *terrain = nullptr, *albedo = nullptr,
             *objects = nullptr, *renderer = nullptr, *noise = nullptr,
             *output = nullptr;
  if (!r.Object("mount", &mount) || !ParseMount(mount, r, &result) ||
      !r.Object("terrain", &terrain) ||
      (terrain && !ParseTerrain(*terrain, r, &result.terrain)) ||
      !r.Object("albedo", &albedo) ||
      (albedo && !ParseAlbedo(*albedo, r, &result.albedo)) ||
      !r.Object("objects", &objects) ||
      (objects && !ParseObjects(*objects, r, &result.objects)) ||
      !r.Object("renderer", &renderer) ||
      (renderer && !ParseRenderer(*renderer, r, &result.renderer)) ||
      !r.Object("noise", &noise) ||
      (noise && !ParseNoise(*noise, r, &result.noise)) ||
      !ParseMotions(r.Find("motions"), r, &result.motions) ||
      !ParseSplits(r.Find("splits"), r, &result.splits) ||
      !r.Object("output", &output)) {
    return false;
  }
  if (output != nullptr) {
    ObjectReader o(*output, source_name, "output", error);
    std::string ground_truth = "all";
    if (!o.Int("preview_width_px", &result.preview_width_px) ||
        !o.String("ground_truth", &ground_truth) || !o.Finish()) {
      return false;
    }
    if (ground_truth != "all" && ground_truth != "targets") {
      return o.Fail("ground_truth", "= \"" + ground_truth +
                                        "\" must be \"all\" or \"targets\"");
    }
    result.ground_truth_for_sources = ground_truth == "all";
  }
  if (!r.Finish() || !result.Check(error)) return false;
  *recipe = result;
  return true;
}

}  // namespace

bool ParseRecipe(const std::string& text, const std::string& source_name,
                 Recipe* recipe, std::string* error) {
  if (ParseRecipeText(text, source_name, recipe, error)) return true;
  // The messages quote the file's keys and strings: one line whatever they
  // hold (fuzz/recipe_fuzzer.cc found a key with a line break in it).
  *error = EscapeControlCharacters(*error);
  return false;
}

bool ReadRecipe(const std::string& path, Recipe* recipe, std::string* error) {
  std::string text;
  if (!ReadFileToString(path, &text, error)) return false;
  return ParseRecipe(text, path, recipe, error);
}

}  // namespace fls3d
