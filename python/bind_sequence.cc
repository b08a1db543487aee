// fls3d.read_sequence: a sequence folder (FORMAT.md) as numpy arrays. The
// images are read when asked for (Sequence.image, .mask, .elevation, or the
// lazy mappings images / masks of the Python package).
#include <pybind11/stl.h>

#include <memory>

#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "python/bindings.h"

namespace fls3d {
namespace python {
namespace {

// The folder's metadata and its sonar model (which must outlive problems
// built from it: both live in this object).
struct PySequence {
  Sequence sequence;
  std::unique_ptr<SonarModel> sonar;
};

std::shared_ptr<PySequence> ReadSequence(const std::string& path) {
  auto result = std::make_shared<PySequence>();
  std::string error;
  if (!LoadSequence(path, &result->sequence, &error)) {
    throw py::value_error(error);
  }
  result->sonar = std::make_unique<SonarModel>(result->sequence.sonar);
  return result;
}

void RequireFrame(const PySequence& s, const std::string& name) {
  if (s.sequence.FrameIndex(name) < 0) {
    throw py::key_error("no frame '" + name + "' in " + s.sequence.root +
                        "/frames.csv");
  }
}

py::array_t<float> FrameImage(const PySequence& s, const std::string& name) {
  RequireFrame(s, name);
  Image image;
  std::string error;
  if (!LoadImage(s.sequence, name, &image, &error)) {
    throw py::value_error(error);
  }
  return ArrayFromImage(std::move(image));
}

py::array_t<uint8_t> FrameMask(const PySequence& s, const std::string& name) {
  RequireFrame(s, name);
  Image image;
  Mask mask;
  std::string error;
  if (!LoadImage(s.sequence, name, &image, &error) ||
      !LoadMask(s.sequence, name, image, &mask, &error)) {
    throw py::value_error(error);
  }
  return ArrayFromMask(mask);
}

py::object FrameElevation(const PySequence& s, const std::string& name) {
  RequireFrame(s, name);
  Image elevation;
  bool present = false;
  std::string error;
  if (!LoadGroundTruthElevation(s.sequence, name, &elevation, &present,
                                &error)) {
    throw py::value_error(error);
  }
  if (!present) return py::none();
  return ArrayFromImage(std::move(elevation));
}

// Everything fls3d.solve takes for one triplet (by index, or by its target
// frame's name), as the CLI reads it.
py::dict TripletArrays(const PySequence& s, const py::object& which) {
  const std::vector<Triplet>& triplets = s.sequence.triplets;
  const Triplet* triplet = nullptr;
  if (py::isinstance<py::int_>(which)) {
    const int index = which.cast<int>();
    if (index < 0 || index >= static_cast<int>(triplets.size())) {
      throw py::index_error("triplet " + std::to_string(index) +
                            " out of range (" +
                            std::to_string(triplets.size()) + " triplets)");
    }
    triplet = &triplets[index];
  } else {
    const std::string target = py::str(which);
    for (const Triplet& t : triplets) {
      if (t.target == target) triplet = &t;
    }
    if (triplet == nullptr) {
      throw py::key_error("no triplet with target '" + target + "'");
    }
  }
  TripletData data;
  std::string error;
  if (!LoadTripletData(s.sequence, *triplet, *s.sonar, &data, &error)) {
    throw py::value_error(error);
  }
  py::list sources, source_from_target, motion_prior_sigma;
  for (ElevationSource& source : data.problem.sources) {
    source_from_target.append(MatrixFromRigid(source.source_from_target));
    // frames.csv's navigation σ, which the CLI's refine_motion takes.
    motion_prior_sigma.append(ArrayFromMotionSigma(source.motion_prior_sigma));
    sources.append(ArrayFromImage(std::move(source.image)));
  }
  py::dict d;
  d["target_name"] = triplet->target;
  d["source_names"] = py::make_tuple(triplet->prev, triplet->next);
  d["mask"] = ArrayFromMask(data.problem.mask);
  d["target"] = ArrayFromImage(std::move(data.problem.target));
  d["sources"] = sources;
  d["source_from_target"] = source_from_target;
  d["motion_prior_sigma"] = motion_prior_sigma;
  d["truth_elevation_rad"] =
      data.has_truth
          ? py::object(ArrayFromImage(std::move(data.truth_elevation_rad)))
          : py::object(py::none());
  return d;
}

}  // namespace

void BindSequence(py::module_& m) {
  py::class_<PySequence, std::shared_ptr<PySequence>>(
      m, "Sequence", py::dynamic_attr(),
      "A sequence folder (FORMAT.md); see read_sequence.")
      .def_property_readonly(
          "root", [](const PySequence& s) { return s.sequence.root; })
      .def_property_readonly(
          "sonar", [](const PySequence& s) { return *s.sonar; },
          "The SonarModel of sonar.json.")
      .def_property_readonly(
          "frames",
          [](const PySequence& s) {
            std::vector<std::string> names;
            for (const FramePose& f : s.sequence.frames)
              names.push_back(f.name);
            return names;
          },
          "Frame names in time order (frames.csv).")
      .def_property_readonly(
          "poses",
          [](const PySequence& s) {
            py::dict poses;
            for (const FramePose& f : s.sequence.frames) {
              poses[py::str(f.name)] = MatrixFromRigid(f.world_from_sonar);
            }
            return poses;
          },
          "Frame name -> world_from_sonar, a 4 x 4 transform.")
      .def_property_readonly(
          "triplets",
          [](const PySequence& s) {
            py::list triplets;
            for (const Triplet& t : s.sequence.triplets) {
              triplets.append(py::make_tuple(t.target, t.prev, t.next));
            }
            return triplets;
          },
          "(target, prev, next) names (triplets.csv or the default ones).")
      .def("image", &FrameImage, py::arg("name"),
           "images/NAME.png as float32 H x W intensities in [0, 1].")
      .def("mask", &FrameMask, py::arg("name"),
           "masks/NAME.png (or intensity > 0.01) as uint8 H x W 0/1.")
      .def("elevation", &FrameElevation, py::arg("name"),
           "elevation/NAME.npy [rad] as float32 H x W, or None.")
      .def("triplet", &TripletArrays, py::arg("which"),
           "A triplet (index or target name) as a dict: target, sources, "
           "source_from_target, motion_prior_sigma (per source, frames.csv's "
           "navigation sigma for refine_motion; zeros = none), mask, "
           "truth_elevation_rad, names.");
  m.def("_read_sequence", &ReadSequence, py::arg("path"));
}

}  // namespace python
}  // namespace fls3d
