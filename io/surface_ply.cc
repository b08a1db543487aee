#include "io/surface_ply.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include "io/atomic_file.h"

namespace fls3d {
namespace {

constexpr char kMagic[] = "ply\nformat binary_little_endian 1.0\n";
constexpr size_t kVertexBytes = 3 * sizeof(float);
constexpr size_t kEdgeBytes = 2 * sizeof(int32_t);

// The header lines after the format line, comments skipped.
bool HeaderLines(const std::string& bytes, const std::string& path,
                 std::vector<std::string>* lines, size_t* body,
                 std::string* error) {
  if (bytes.compare(0, std::strlen(kMagic), kMagic) != 0) {
    *error = path + ": not a binary little-endian PLY (bad magic or format)";
    return false;
  }
  size_t at = std::strlen(kMagic);
  // A header longer than 64 KiB is not one of ours.
  while (at < bytes.size() && at < 65536) {
    const size_t end = bytes.find('\n', at);
    if (end == std::string::npos) break;
    const std::string line = bytes.substr(at, end - at);
    at = end + 1;
    if (line == "end_header") {
      *body = at;
      return true;
    }
    if (line.rfind("comment", 0) != 0) lines->push_back(line);
  }
  *error = path + ": PLY header has no end_header";
  return false;
}

// "element NAME COUNT" with 0 <= COUNT <= limit.
bool ParseElement(const std::string& line, const std::string& name,
                  size_t limit, const std::string& path, size_t* count,
                  std::string* error) {
  const std::string prefix = "element " + name + " ";
  if (line.rfind(prefix, 0) == 0) {
    const std::string digits = line.substr(prefix.size());
    if (!digits.empty() && digits.size() <= 12 &&
        digits.find_first_not_of("0123456789") == std::string::npos) {
      *count = std::stoull(digits);
      if (*count <= limit) return true;
    }
  }
  *error = path + ": PLY header line '" + line + "': expected '" + prefix +
           "COUNT' with a count the file can hold";
  return false;
}

}  // namespace

std::string SurfacePlyBytes(const SurfacePolylines& surface) {
  std::ostringstream header;
  header << kMagic
         << "comment fls3d sensed surface: beam-centre sections of the "
            "ensonified surface, sonar frame (x forward, y positive azimuth, "
            "z = x cross y), metres\n"
         << "element vertex " << surface.vertices.size() << "\n"
         << "property float x\nproperty float y\nproperty float z\n"
         << "element edge " << surface.edges.size() << "\n"
         << "property int vertex1\nproperty int vertex2\nend_header\n";
  std::string bytes = header.str();
  const size_t body = bytes.size();
  bytes.resize(body + surface.vertices.size() * kVertexBytes +
               surface.edges.size() * kEdgeBytes);
  char* out = bytes.data() + body;
  // x86-64 and ARM64 are little-endian: the in-memory bytes are the file's.
  for (const Eigen::Vector3f& v : surface.vertices) {
    std::memcpy(out, v.data(), kVertexBytes);
    out += kVertexBytes;
  }
  for (const auto& e : surface.edges) {
    std::memcpy(out, e.data(), kEdgeBytes);
    out += kEdgeBytes;
  }
  return bytes;
}

bool WriteSurfacePly(const std::string& path, const SurfacePolylines& surface,
                     std::string* error) {
  return WriteFileAtomically(path, SurfacePlyBytes(surface), error);
}

bool ReadSurfacePly(const std::string& path, double max_radius_m,
                    SurfacePolylines* surface, std::string* error) {
  std::string bytes;
  if (!ReadFileToString(path, &bytes, error)) return false;
  std::vector<std::string> lines;
  size_t body = 0;
  if (!HeaderLines(bytes, path, &lines, &body, error)) return false;
  const std::vector<std::string> expected = {
      "", "property float x",     "property float y",    "property float z",
      "", "property int vertex1", "property int vertex2"};
  if (lines.size() != expected.size()) {
    *error = path +
             ": PLY header must declare exactly vertex (float x, y, z) "
             "and edge (int vertex1, vertex2)";
    return false;
  }
  for (size_t k = 0; k < expected.size(); ++k) {
    if (!expected[k].empty() && lines[k] != expected[k]) {
      *error = path + ": PLY header line '" + lines[k] + "': expected '" +
               expected[k] + "'";
      return false;
    }
  }
  const size_t data = bytes.size() - body;
  size_t num_vertices = 0, num_edges = 0;
  if (!ParseElement(lines[0], "vertex", data / kVertexBytes, path,
                    &num_vertices, error) ||
      !ParseElement(lines[4], "edge", data / kEdgeBytes, path, &num_edges,
                    error)) {
    return false;
  }
  if (num_vertices * kVertexBytes + num_edges * kEdgeBytes != data) {
    *error =
        path + ": PLY data is " + std::to_string(data) +
        " bytes, the header's counts need " +
        std::to_string(num_vertices * kVertexBytes + num_edges * kEdgeBytes);
    return false;
  }
  SurfacePolylines out;
  out.vertices.resize(num_vertices);
  out.edges.resize(num_edges);
  const char* in = bytes.data() + body;
  for (size_t k = 0; k < num_vertices; ++k, in += kVertexBytes) {
    std::memcpy(out.vertices[k].data(), in, kVertexBytes);
    const float norm = out.vertices[k].norm();
    if (!std::isfinite(norm) || norm > max_radius_m) {
      *error = path + ": vertex " + std::to_string(k) +
               " is not finite or lies farther than " +
               std::to_string(max_radius_m) + " m from the sonar";
      return false;
    }
  }
  for (size_t k = 0; k < num_edges; ++k, in += kEdgeBytes) {
    std::memcpy(out.edges[k].data(), in, kEdgeBytes);
    for (int32_t v : out.edges[k]) {
      if (v < 0 || static_cast<size_t>(v) >= num_vertices) {
        *error = path + ": edge " + std::to_string(k) + " names vertex " +
                 std::to_string(v) + " of " + std::to_string(num_vertices);
        return false;
      }
    }
  }
  *surface = std::move(out);
  return true;
}

}  // namespace fls3d
