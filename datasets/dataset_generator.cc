#include "datasets/dataset_generator.h"

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "datasets/random.h"
#include "datasets/scene.h"
#include "datasets/sensed_surface.h"
#include "datasets/sensor_noise.h"
#include "datasets/sonar_renderer.h"
#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "io/npy_file.h"
#include "io/pictures.h"
#include "io/sequence.h"
#include "io/surface_ply.h"
#include "util/timer.h"

namespace fls3d {
namespace {

bool Exists(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0;
}

std::string IndexName(int i) {
  char buffer[16];
  std::snprintf(buffer, sizeof(buffer), "%06d", i);
  return buffer;
}

int SplitIndex(const std::string& name) {
  return name == "train" ? 0 : name == "val" ? 1 : 2;
}

Scene BuildScene(const Recipe& recipe, uint64_t terrain_seed, int num_threads) {
  Scene scene(
      GenerateTerrain(recipe.terrain, DeriveSeed(terrain_seed, 0), num_threads),
      AlbedoTexture(recipe.albedo, DeriveSeed(terrain_seed, 1)));
  const ObjectOptions& objects = recipe.objects;
  if (objects.per_100m2 <= 0.0) return scene;
  Random random(DeriveSeed(terrain_seed, 2));
  const double extent = recipe.terrain.extent_m;
  const int count = static_cast<int>(
      std::lround(objects.per_100m2 * extent * extent / 100.0));
  for (int k = 0; k < count; ++k) {
    const double x = random.Uniform(0.0, extent),
                 y = random.Uniform(0.0, extent);
    const double yaw = random.Uniform(0.0, 2.0 * kPi);
    const double size = random.Uniform(objects.min_size_m, objects.max_size_m);
    const double aspect = random.Uniform(0.6, 1.0),
                 tall = random.Uniform(0.4, 1.0);
    const std::string& kind =
        objects.kinds[static_cast<size_t>(random.Uniform() *
                                          objects.kinds.size()) %
                      objects.kinds.size()];
    if (kind == "box") {
      scene.AddObjectOnSeabed(SceneObject::Kind::kBox, x, y,
                              Eigen::Vector3d(size, aspect * size, tall * size),
                              yaw, objects.reflectivity);
    } else if (kind == "cylinder") {
      scene.AddObjectOnSeabed(
          SceneObject::Kind::kCylinder, x, y,
          Eigen::Vector3d(0.5 * size, 0.5 * size, tall * size), yaw,
          objects.reflectivity);
    } else {
      scene.AddObjectOnSeabed(
          SceneObject::Kind::kRock, x, y,
          Eigen::Vector3d(0.5 * size, 0.5 * aspect * size, 0.5 * tall * size),
          yaw, objects.reflectivity);
    }
  }
  return scene;
}

struct FrameOutput {
  std::string name;
  Rigid3d world_from_sonar;
  bool ground_truth = true;
  bool surface = false;  // write surface/NAME.ply (triplet targets)
};

// surface/NAME.ply: the dense ground truth eval compares clouds against,
// traced with the renderer's ray density and joining rule.
bool WriteSensedSurface(const Scene& scene, const SonarModel& sonar,
                        const RendererOptions& renderer,
                        const std::string& root, const FrameOutput& frame_out,
                        std::string* error) {
  SensedSurfaceOptions options;
  options.elevation_rays = renderer.elevation_rays;
  options.min_graze_deg = renderer.min_graze_deg;
  options.num_threads = renderer.num_threads;
  return WriteSurfacePly(
      JoinPath(root, "surface/" + frame_out.name + ".ply"),
      TraceSensedSurface(scene, sonar, frame_out.world_from_sonar, options),
      error);
}

bool WriteOneFrame(const Recipe& recipe, const SonarModel& sonar,
                   const std::string& root, const FrameOutput& frame_out,
                   const RenderedFrame& frame, uint64_t noise_seed,
                   GenerateSummary* summary, std::string* error) {
  Mask mask(frame.intensity.rows(), frame.intensity.cols());
  size_t signal = 0, non_bijective = 0;
  for (size_t k = 0; k < mask.size(); ++k) {
    mask[k] = frame.intensity.data()[k] > recipe.mask_threshold ? 1 : 0;
    signal += mask[k];
    if (mask[k] && frame.elevation_spread_rad.data()[k] > DegToRad(0.5)) {
      ++non_bijective;
    }
  }
  summary->signal_fraction += static_cast<double>(signal) / mask.size();
  summary->non_bijective_fraction +=
      signal > 0 ? static_cast<double>(non_bijective) / signal : 0.0;
  Image image = frame.intensity;
  ApplyReceiverGain(recipe.noise, noise_seed, sonar.geometry().range_min_m,
                    sonar.range_resolution_m(), &image);
  ApplySensorNoise(recipe.noise, noise_seed, &image);
  const std::string& name = frame_out.name;
  if (!WriteFrame(root, name, image, &mask,
                  frame_out.ground_truth ? &frame.elevation_rad : nullptr,
                  error)) {
    return false;
  }
  if (frame_out.ground_truth &&
      (!WriteNpyFloat32(JoinPath(root, "elevation_spread/" + name + ".npy"),
                        frame.elevation_spread_rad, error) ||
       !WriteNpyFloat32(JoinPath(root, "hits/" + name + ".npy"), frame.hits,
                        error))) {
    return false;
  }
  if (recipe.preview_width_px > 0) {
    const Picture picture =
        GreyPicture(FanView(sonar, image, recipe.preview_width_px));
    if (!WritePicture(JoinPath(root, "preview/" + name + ".png"), picture,
                      error)) {
      return false;
    }
  }
  return true;
}

// Refuses a folder that already holds a sequence, then makes the folders a
// sequence needs (preview/ only when the recipe asks for previews).
bool PrepareSequenceFolder(const Recipe& recipe, const std::string& output_dir,
                           std::string* error) {
  for (const char* file : {"sonar.json", "frames.csv", "images"}) {
    if (Exists(JoinPath(output_dir, file))) {
      *error = JoinPath(output_dir, file) +
               ": already exists; refusing to overwrite a sequence (choose an "
               "empty --output folder)";
      return false;
    }
  }
  for (const char* folder :
       {"", "images", "masks", "elevation", "elevation_spread", "hits",
        "surface", "preview"}) {
    if (std::string(folder) == "preview" && recipe.preview_width_px == 0)
      continue;
    if (!MakeDirectories(JoinPath(output_dir, folder), error)) return false;
  }
  return true;
}

// What every triplet of one sequence shares.
struct SequenceContext {
  const Recipe& recipe;
  const SonarModel& sonar;
  const RendererOptions& renderer;
  const std::string& output_dir;
  const GenerateOptions& options;
  uint64_t split_seed;
  // Horizontal distance from the sonar to the middle of the imaged range on
  // a flat seabed: the seabed is put at mount height below the sonar there.
  double d_mid;
};

// The pose frames.csv records for a frame rendered at `world_from_sonar`:
// itself, or with options' navigation noise (dataset_generator.h).
FramePose NavigationPose(const GenerateOptions& options,
                         const std::string& name,
                         const Rigid3d& world_from_sonar, uint64_t seed) {
  FramePose frame{name, world_from_sonar};
  if (options.pose_noise_rot_deg == 0.0) return frame;
  Random random(seed);
  const double rot_rad = options.pose_noise_rot_deg * kPi / 180.0;
  Eigen::Vector3d w, t;
  for (int k = 0; k < 3; ++k) w[k] = rot_rad * random.Normal();
  for (int k = 0; k < 3; ++k)
    t[k] = options.pose_noise_trans_m * random.Normal();
  frame.world_from_sonar = world_from_sonar * RigidFromRotationVector(w, t);
  frame.rot_sigma_rad = rot_rad;
  frame.trans_sigma_m = options.pose_noise_trans_m;
  return frame;
}

// Samples triplet i's pose and motions over `scene`, renders and writes its
// three frames (and the target's sensed surface), and records their poses
// in frames[3i..3i+2] (as navigation records them) and true_frames[3i..3i+2]
// and the triplet in *triplet.
bool RenderTriplet(const SequenceContext& c, const Scene& scene, int i,
                   std::vector<FramePose>* frames,
                   std::vector<FramePose>* true_frames, Triplet* triplet,
                   GenerateSummary* summary, std::string* error) {
  const Recipe& recipe = c.recipe;
  const double lo = recipe.pose_margin_m;
  const double hi = recipe.terrain.extent_m - recipe.pose_margin_m;
  const uint64_t sample_seed = DeriveSeed(c.split_seed, i);
  Random random(sample_seed);
  const double x = random.Uniform(lo, hi), y = random.Uniform(lo, hi);
  const double yaw = random.Uniform(0.0, 2.0 * kPi);
  const double ground = scene.terrain().Height(x + c.d_mid * std::cos(yaw),
                                               y + c.d_mid * std::sin(yaw));
  const Rigid3d world_from_target =
      MountedPose(recipe.mount, x, y, yaw, ground);
  const MotionSpec& motion = recipe.motions[i % recipe.motions.size()];
  const Rigid3d prev_delta = SampleMotion(motion, &random);
  const Rigid3d next_delta = SampleMotion(motion, &random);
  const std::string base = IndexName(i);
  const FrameOutput outputs[3] = {
      {base + "_prev", world_from_target * prev_delta,
       recipe.ground_truth_for_sources},
      {base, world_from_target, true, true},
      {base + "_next", world_from_target * next_delta,
       recipe.ground_truth_for_sources}};
  for (int f = 0; f < 3; ++f) {
    RenderedFrame frame;
    RenderSonarFrame(scene, c.sonar, outputs[f].world_from_sonar, c.renderer,
                     &frame);
    if (!WriteOneFrame(recipe, c.sonar, c.output_dir, outputs[f], frame,
                       DeriveSeed(sample_seed, 100 + f), summary, error) ||
        (outputs[f].surface &&
         !WriteSensedSurface(scene, c.sonar, c.renderer, c.output_dir,
                             outputs[f], error))) {
      return false;
    }
    (*true_frames)[3 * i + f] =
        FramePose{outputs[f].name, outputs[f].world_from_sonar};
    (*frames)[3 * i + f] =
        NavigationPose(c.options, outputs[f].name, outputs[f].world_from_sonar,
                       DeriveSeed(sample_seed, 200 + f));
  }
  *triplet = Triplet{base, base + "_prev", base + "_next"};
  return true;
}

}  // namespace

bool GenerateOptions::Check(std::string* error) const {
  if (split != "train" && split != "val" && split != "test") {
    *error = "split = \"" + split + "\" must be train, val or test";
    return false;
  }
  if (triplets < 0 || triplets > kMaxTriplets) {
    *error = "triplets = " + std::to_string(triplets) + " must be in [0, " +
             std::to_string(kMaxTriplets) + "]";
    return false;
  }
  if (num_threads < 0) {
    *error = "num_threads = " + std::to_string(num_threads) + " must be >= 0";
    return false;
  }
  if (!(pose_noise_rot_deg >= 0.0 && pose_noise_rot_deg <= kMaxRotSigmaDeg)) {
    *error = "pose_noise_rot_deg = " + csv::FormatDouble(pose_noise_rot_deg) +
             " must be in [0, " + csv::FormatDouble(kMaxRotSigmaDeg) + "]";
    return false;
  }
  if (!(pose_noise_trans_m >= 0.0 && pose_noise_trans_m <= kMaxTransSigmaM)) {
    *error = "pose_noise_trans_m = " + csv::FormatDouble(pose_noise_trans_m) +
             " must be in [0, " + csv::FormatDouble(kMaxTransSigmaM) + "]";
    return false;
  }
  if ((pose_noise_rot_deg > 0.0) != (pose_noise_trans_m > 0.0)) {
    *error =
        "pose_noise_rot_deg and pose_noise_trans_m must be both 0 or both > 0";
    return false;
  }
  return true;
}

bool GenerateSequence(const Recipe& recipe, const GenerateOptions& options,
                      const std::string& output_dir, GenerateSummary* summary,
                      std::string* error) {
  const Stopwatch stopwatch;
  if (!options.Check(error) || !recipe.Check(error)) return false;
  const SplitSpec* split = recipe.FindSplit(options.split);
  if (split == nullptr) {
    *error = recipe.source + ": splits." + options.split +
             " is not defined in this recipe";
    return false;
  }
  if (!PrepareSequenceFolder(recipe, output_dir, error)) return false;
  const int num_triplets = options.triplets > 0  ? options.triplets
                           : options.table1_size ? split->table1_triplets
                                                 : split->triplets;
  const SonarModel sonar(recipe.sonar);
  RendererOptions renderer = recipe.renderer;
  renderer.num_threads = options.num_threads;
  const double r_mid =
      0.5 * (recipe.sonar.range_min_m + recipe.sonar.range_max_m);
  const SequenceContext context{
      recipe,
      sonar,
      renderer,
      output_dir,
      options,
      DeriveSeed(recipe.seed, SplitIndex(split->name)),
      std::sqrt(std::max(
          0.0, r_mid * r_mid - recipe.mount.height_m * recipe.mount.height_m))};

  std::vector<FramePose> frames(3 * num_triplets);
  std::vector<FramePose> true_frames(3 * num_triplets);
  std::vector<Triplet> triplets(num_triplets);
  *summary = GenerateSummary();
  // Triplets take the split's terrains in turn; each terrain is built once.
  const int num_terrains = static_cast<int>(split->terrain_seeds.size());
  for (int t = 0; t < num_terrains && t < num_triplets; ++t) {
    const Scene scene =
        BuildScene(recipe, split->terrain_seeds[t], options.num_threads);
    for (int i = t; i < num_triplets; i += num_terrains) {
      if (!RenderTriplet(context, scene, i, &frames, &true_frames, &triplets[i],
                         summary, error)) {
        return false;
      }
    }
  }
  // frames_true.csv before the metadata that completes the sequence.
  if ((options.pose_noise_rot_deg > 0.0 &&
       !WriteFramesCsv(JoinPath(output_dir, kTrueFramesFile), true_frames,
                       error)) ||
      !WriteSequenceMetadata(output_dir, recipe.sonar, frames, triplets,
                             error)) {
    return false;
  }
  summary->triplets = num_triplets;
  summary->frames = 3 * num_triplets;
  if (summary->frames > 0) {
    summary->signal_fraction /= summary->frames;
    summary->non_bijective_fraction /= summary->frames;
  }
  summary->seconds = stopwatch.ElapsedSeconds();
  return true;
}

}  // namespace fls3d
