#include "io/frames_csv.h"

#include <cmath>
#include <limits>
#include <map>

#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "io/excerpt.h"

namespace fls3d {
namespace {

using csv::CsvRow;
using csv::CsvTable;
using csv::FormatDouble;
using csv::ParseCsvTable;
using csv::ParseFiniteDouble;

// FORMAT.md's header, in the order the columns are written.
const std::vector<std::string>& FrameColumns() {
  static const std::vector<std::string> columns = {"name", "tx", "ty", "tz",
                                                   "qx",   "qy", "qz", "qw"};
  return columns;
}

// A quaternion whose norm is off by more than this is an input error rather
// than rounding in the writer.
constexpr double kQuaternionNormTolerance = 1e-3;

constexpr double kPi = 3.14159265358979323846;
const char kRotSigmaColumn[] = "rot_sigma_deg";
const char kTransSigmaColumn[] = "trans_sigma_m";

// The index of optional column `name` in the header, -1 when absent; false
// with a message when it is there twice.
bool FindOptionalColumn(const CsvTable& table, const std::string& path,
                        const std::string& name, int* column,
                        std::string* error) {
  *column = -1;
  for (size_t i = 0; i < table.header.size(); ++i) {
    if (table.header[i] != name) continue;
    if (*column >= 0) {
      *error = path + ": header names column '" + name + "' twice";
      return false;
    }
    *column = static_cast<int>(i);
  }
  return true;
}

// The σ columns (rot, trans; -1 when absent): both or neither.
bool FindSigmaColumns(const CsvTable& table, const std::string& path, int* rot,
                      int* trans, std::string* error) {
  if (!FindOptionalColumn(table, path, kRotSigmaColumn, rot, error) ||
      !FindOptionalColumn(table, path, kTransSigmaColumn, trans, error)) {
    return false;
  }
  if ((*rot < 0) != (*trans < 0)) {
    *error = path + ": header has column '" +
             std::string(*rot < 0 ? kTransSigmaColumn : kRotSigmaColumn) +
             "' without '" +
             std::string(*rot < 0 ? kRotSigmaColumn : kTransSigmaColumn) +
             "' (the navigation σ columns go together)";
    return false;
  }
  return true;
}

// A σ field: finite, in (0, max].
bool ParseSigma(const CsvRow& row, int column, const std::string& path,
                const std::string& name, double max, double* value,
                std::string* error) {
  if (!ParseFiniteDouble(row.fields[column], path, row.line, name, value,
                         error)) {
    return false;
  }
  if (*value > 0.0 && *value <= max) return true;
  *error = path + ":" + std::to_string(row.line) + ": column '" + name +
           "': " + FormatDouble(*value) + " must be in (0, " +
           FormatDouble(max) + "]";
  return false;
}

}  // namespace

bool CheckFrameName(const std::string& name, std::string* error) {
  std::string reason;
  if (name.empty()) {
    reason = "is empty";
  } else if (name == "." || name == "..") {
    reason = "is not a file name";
  } else if (name.front() == ' ' || name.back() == ' ') {
    reason = "has surrounding spaces";
  } else {
    for (const char c : name) {
      if (c == '/' || c == '\\') {
        reason = "contains a path separator";
      } else if (c == ',') {
        reason = "contains a comma";
      } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
        reason = "contains a control character";
      }
      if (!reason.empty()) break;
    }
  }
  if (reason.empty()) return true;
  if (error != nullptr) *error = "frame name '" + Excerpt(name) + "' " + reason;
  return false;
}

bool ReadFramesCsv(const std::string& path, std::vector<FramePose>* frames,
                   std::string* error) {
  std::string text;
  if (!ReadFileToString(path, &text, error)) return false;
  CsvTable table;
  if (!ParseCsvTable(text, path, FrameColumns(), &table, error)) return false;

  int rot_column = -1, trans_column = -1;
  if (!FindSigmaColumns(table, path, &rot_column, &trans_column, error)) {
    return false;
  }
  std::vector<FramePose> result;
  std::map<std::string, int> line_of_name;
  for (const CsvRow& row : table.rows) {
    const std::string where = path + ":" + std::to_string(row.line) + ": ";
    FramePose frame;
    frame.name = row.fields[table.column[0]];
    std::string name_error;
    if (!CheckFrameName(frame.name, &name_error)) {
      *error = where + "column 'name': " + name_error;
      return false;
    }
    const auto inserted = line_of_name.emplace(frame.name, row.line);
    if (!inserted.second) {
      *error = where + "column 'name': duplicate frame name '" +
               Excerpt(frame.name) + "' (first on line " +
               std::to_string(inserted.first->second) + ")";
      return false;
    }
    double v[7];  // tx, ty, tz, qx, qy, qz, qw
    for (int k = 0; k < 7; ++k) {
      if (!ParseFiniteDouble(row.fields[table.column[k + 1]], path, row.line,
                             FrameColumns()[k + 1], &v[k], error)) {
        return false;
      }
    }
    // Eigen's constructor takes (w, x, y, z).
    Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    const double norm = q.norm();
    if (!std::isfinite(norm) ||
        std::abs(norm - 1.0) > kQuaternionNormTolerance) {
      *error = where + "columns 'qx,qy,qz,qw': quaternion (" +
               FormatDouble(v[3]) + ", " + FormatDouble(v[4]) + ", " +
               FormatDouble(v[5]) + ", " + FormatDouble(v[6]) + ") has norm " +
               FormatDouble(norm) + ", must be 1 within 0.001";
      return false;
    }
    // A quaternion that is unit to machine precision is kept as written, so
    // that WriteFramesCsv -> ReadFramesCsv round trips bit-exactly.
    if (std::abs(norm - 1.0) > 4 * std::numeric_limits<double>::epsilon()) {
      q.normalize();
    }
    frame.world_from_sonar = Rigid3d(q, Eigen::Vector3d(v[0], v[1], v[2]));
    if (rot_column >= 0) {
      double rot_deg = 0.0;
      if (!ParseSigma(row, rot_column, path, kRotSigmaColumn, kMaxRotSigmaDeg,
                      &rot_deg, error) ||
          !ParseSigma(row, trans_column, path, kTransSigmaColumn,
                      kMaxTransSigmaM, &frame.trans_sigma_m, error)) {
        return false;
      }
      frame.rot_sigma_rad = rot_deg * kPi / 180.0;
    }
    result.push_back(std::move(frame));
  }
  if (result.empty()) {
    *error = path + ": no frames after the header";
    return false;
  }
  *frames = std::move(result);
  return true;
}

bool WriteFramesCsv(const std::string& path,
                    const std::vector<FramePose>& frames, std::string* error) {
  bool with_sigma = false;
  for (const FramePose& frame : frames) {
    with_sigma |= frame.rot_sigma_rad != 0.0 || frame.trans_sigma_m != 0.0;
  }
  std::string text = csv::JoinNames(FrameColumns());
  if (with_sigma) {
    text += std::string(",") + kRotSigmaColumn + "," + kTransSigmaColumn;
  }
  text += "\n";
  for (size_t i = 0; i < frames.size(); ++i) {
    const FramePose& frame = frames[i];
    std::string name_error;
    if (!CheckFrameName(frame.name, &name_error)) {
      *error = path + ": frame " + std::to_string(i) + ": " + name_error;
      return false;
    }
    const double rot_sigma_deg = frame.rot_sigma_rad * 180.0 / kPi;
    if (with_sigma &&
        !(rot_sigma_deg > 0.0 && rot_sigma_deg <= kMaxRotSigmaDeg &&
          frame.trans_sigma_m > 0.0 &&
          frame.trans_sigma_m <= kMaxTransSigmaM)) {
      *error = path + ": frame '" + frame.name + "': navigation σ (" +
               FormatDouble(rot_sigma_deg) + " deg, " +
               FormatDouble(frame.trans_sigma_m) +
               " m) out of bounds; with σ columns every frame needs both";
      return false;
    }
    const Eigen::Vector3d& t = frame.world_from_sonar.translation;
    const Eigen::Quaterniond& q = frame.world_from_sonar.rotation;
    const double values[7] = {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
    text += csv::CsvField(frame.name);
    for (const double value : values) {
      if (!std::isfinite(value)) {
        *error = path + ": frame '" + frame.name + "': non-finite pose value " +
                 FormatDouble(value);
        return false;
      }
      text += "," + FormatDouble(value);
    }
    if (with_sigma) {
      text += "," + FormatDouble(rot_sigma_deg) + "," +
              FormatDouble(frame.trans_sigma_m);
    }
    text += "\n";
  }
  return WriteFileAtomically(path, text, error);
}

}  // namespace fls3d
