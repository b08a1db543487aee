#include "aris/aris_beam_table.h"

#include <algorithm>
#include <cctype>

#include "io/atomic_file.h"
#include "io/csv_table.h"

namespace fls3d {

bool ParseArisBeamTable(const std::string& text, const std::string& source,
                        ArisBeamTable* table, std::string* error) {
  const std::vector<std::string> columns = {"beam", "center_deg", "left_deg",
                                            "right_deg"};
  csv::CsvTable csv_table;
  if (!csv::ParseCsvTable(text, source, columns, &csv_table, error)) {
    return false;
  }
  ArisBeamTable result;
  result.source = source;
  for (const csv::CsvRow& row : csv_table.rows) {
    double values[4];
    for (int c = 0; c < 4; ++c) {
      if (!csv::ParseFiniteDouble(row.fields[csv_table.column[c]], source,
                                  row.line, columns[c], &values[c], error)) {
        return false;
      }
    }
    const std::string where = source + ":" + std::to_string(row.line) + ": ";
    const double expected_beam = static_cast<double>(result.beams.size());
    if (values[0] != expected_beam) {
      *error = where + "column 'beam': " + row.fields[csv_table.column[0]] +
               " where beam " + std::to_string(result.beams.size()) +
               " was expected (rows must list beams 0, 1, 2, ... in order)";
      return false;
    }
    ArisBeam beam{values[1], values[2], values[3]};
    if (!(beam.left_deg <= beam.center_deg &&
          beam.center_deg <= beam.right_deg)) {
      *error = where + "beam " + row.fields[csv_table.column[0]] +
               ": center_deg must lie between left_deg and right_deg";
      return false;
    }
    if (!result.beams.empty() &&
        !(beam.center_deg > result.beams.back().center_deg)) {
      *error = where + "column 'center_deg': not strictly increasing";
      return false;
    }
    result.beams.push_back(beam);
  }
  if (result.beams.size() < 2) {
    *error = source + ": a beam table needs at least 2 beams, got " +
             std::to_string(result.beams.size());
    return false;
  }
  *table = std::move(result);
  return true;
}

bool ReadArisBeamTable(const std::string& path, ArisBeamTable* table,
                       std::string* error) {
  std::string text;
  if (!ReadFileToString(path, &text, error)) return false;
  return ParseArisBeamTable(text, path, table, error);
}

std::string ArisBeamTableName(int num_beams) {
  switch (num_beams) {
    case 48:
      return "beam_angles_ARIS1800_1200_48.csv";
    case 96:
      return "beam_angles_ARIS1800_96.csv";
    case 64:
      return "beam_angles_ARIS3000_64.csv";
    case 128:
      return "beam_angles_ARIS3000_128.csv";
    default:
      return "";
  }
}

bool BuiltInArisBeamTable(int num_beams, ArisBeamTable* table,
                          std::string* error) {
  const std::string name = ArisBeamTableName(num_beams);
  const char* text = name.empty() ? nullptr : BuiltInArisBeamTableText(name);
  if (text == nullptr) {
    *error = "no built-in ARIS beam table for " + std::to_string(num_beams) +
             " beams (pass --beam-table)";
    return false;
  }
  return ParseArisBeamTable(text, "built-in " + name, table, error);
}

bool ParseArisModel(const std::string& name, ArisModel* model) {
  std::string s;
  for (char c : name) {
    s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (s.compare(0, 4, "aris") == 0) s.erase(0, 4);
  if (!s.empty() && (s[0] == ' ' || s[0] == '_' || s[0] == '-')) s.erase(0, 1);
  if (s == "1200")
    *model = ArisModel::kAris1200;
  else if (s == "1800")
    *model = ArisModel::kAris1800;
  else if (s == "3000")
    *model = ArisModel::kAris3000;
  else
    return false;
  return true;
}

std::string ArisModelName(ArisModel model) {
  switch (model) {
    case ArisModel::kAris1200:
      return "ARIS 1200";
    case ArisModel::kAris1800:
      return "ARIS 1800";
    case ArisModel::kAris3000:
      return "ARIS 3000";
    default:
      return "unknown ARIS";
  }
}

bool ArisModelHasBeams(ArisModel model, int num_beams) {
  switch (model) {
    case ArisModel::kAris1200:
      return num_beams == 48;
    case ArisModel::kAris1800:
      return num_beams == 48 || num_beams == 96;
    case ArisModel::kAris3000:
      return num_beams == 64 || num_beams == 128;
    default:
      return false;
  }
}

ArisModel ArisModelFromBeams(int num_beams) {
  if (num_beams == 48 || num_beams == 96) return ArisModel::kAris1800;
  if (num_beams == 64 || num_beams == 128) return ArisModel::kAris3000;
  return ArisModel::kUnknown;
}

// Every ARIS Explorer model has a 14° vertical beam with the standard lens
// (a telephoto lens differs: pass --elevation-aperture-deg).
double ArisElevationApertureDeg(ArisModel /*model*/) { return 14.0; }

bool ApplyArisBeamTable(const ArisBeamTable& table, int num_beams,
                        SonarGeometry* geometry, std::string* error) {
  const int n = static_cast<int>(table.beams.size());
  if (n != num_beams) {
    *error = table.source + ": the table has " + std::to_string(n) +
             " beams, the recording " + std::to_string(num_beams);
    return false;
  }
  // Column j = ARIS beam n-1-j, azimuth negated (header comment).
  geometry->num_beams = n;
  geometry->beam_angles_deg.resize(n);
  for (int j = 0; j < n; ++j) {
    geometry->beam_angles_deg[j] = -table.beams[n - 1 - j].center_deg;
  }
  geometry->azimuth_fov_deg =
      table.beams.back().right_deg - table.beams.front().left_deg;
  return true;
}

}  // namespace fls3d
