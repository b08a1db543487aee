// The manifest.csv of `fls3d label` (label/label_manifest.h) for the Python
// package's LabelDataset: the C++ reader's checks and messages, rows as
// dicts with paths joined onto the manifest's folder.
#include <pybind11/stl.h>

#include "io/png_image.h"
#include "label/label_manifest.h"
#include "python/bindings.h"

namespace fls3d {
namespace python {
namespace {

std::string Resolve(const std::string& folder, const std::string& path) {
  if (path.empty() || path.front() == '/') return path;
  return folder + "/" + path;
}

py::list ReadManifest(const std::string& manifest_csv) {
  std::vector<LabelRecord> records;
  std::string error;
  if (!ReadLabelManifest(manifest_csv, &records, &error)) {
    throw py::value_error(error);
  }
  const size_t slash = manifest_csv.find_last_of('/');
  const std::string folder =
      slash == std::string::npos ? "." : manifest_csv.substr(0, slash);
  py::list rows;
  for (const LabelRecord& r : records) {
    py::dict row;
    row["index"] = r.index;
    row["frame"] = r.frame;
    row["status"] = LabelStatusName(r.status);
    row["image"] = Resolve(folder, r.image);
    row["elevation"] = Resolve(folder, r.elevation);
    row["sigma"] = Resolve(folder, r.sigma);
    row["mask"] = Resolve(folder, r.mask);
    row["mask_npy"] = Resolve(folder, r.mask_npy);
    row["report"] = Resolve(folder, r.report);
    row["observable_fraction"] = r.observable_fraction;
    row["final_cost"] = r.final_cost;
    row["num_training_pixels"] = r.num_training_pixels;
    row["error"] = r.error;
    rows.append(row);
  }
  return rows;
}

py::array_t<float> ReadPng(const std::string& path) {
  Image image;
  std::string error;
  if (!ReadPngImage(path, 0, 0, &image, &error)) throw py::value_error(error);
  return ArrayFromImage(std::move(image));
}

}  // namespace

void BindLabelManifest(py::module_& m) {
  m.def("_read_label_manifest", &ReadManifest, py::arg("manifest_csv"),
        "The rows of a `fls3d label` manifest.csv, paths made absolute or "
        "relative to the current folder.");
  m.def("read_image", &ReadPng, py::arg("path"),
        "An 8- or 16-bit single-channel PNG (FORMAT.md images) as float32 "
        "H x W intensities in [0, 1].");
}

}  // namespace python
}  // namespace fls3d
