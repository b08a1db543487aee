#include "io/triplets_csv.h"

#include <map>
#include <set>

#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "io/excerpt.h"

namespace fls3d {
namespace {

const std::vector<std::string>& TripletColumns() {
  static const std::vector<std::string> columns = {"target", "prev", "next"};
  return columns;
}

}  // namespace

bool ReadTripletsCsv(const std::string& path,
                     const std::vector<FramePose>& frames,
                     std::vector<Triplet>* triplets, std::string* error) {
  std::string text;
  if (!ReadFileToString(path, &text, error)) return false;
  csv::CsvTable table;
  if (!csv::ParseCsvTable(text, path, TripletColumns(), &table, error)) {
    return false;
  }
  std::set<std::string> known;
  for (const FramePose& frame : frames) known.insert(frame.name);

  std::vector<Triplet> result;
  std::map<std::string, int> line_of_target;
  for (const csv::CsvRow& row : table.rows) {
    const std::string where = path + ":" + std::to_string(row.line) + ": ";
    std::string names[3];
    for (int k = 0; k < 3; ++k) {
      names[k] = row.fields[table.column[k]];
      if (known.count(names[k]) == 0) {
        *error = where + "column '" + TripletColumns()[k] +
                 "': unknown frame '" + Excerpt(names[k]) +
                 "' (not in frames.csv)";
        return false;
      }
    }
    // A source equal to the target carries no motion, so no information.
    for (int k = 1; k < 3; ++k) {
      if (names[k] == names[0]) {
        *error = where + "column '" + TripletColumns()[k] + "': frame '" +
                 names[k] + "' is the target itself";
        return false;
      }
    }
    const auto inserted = line_of_target.emplace(names[0], row.line);
    if (!inserted.second) {
      *error = where + "column 'target': duplicate target '" +
               Excerpt(names[0]) + "' (first on line " +
               std::to_string(inserted.first->second) + ")";
      return false;
    }
    result.push_back(Triplet{names[0], names[1], names[2]});
  }
  *triplets = std::move(result);
  return true;
}

bool WriteTripletsCsv(const std::string& path,
                      const std::vector<Triplet>& triplets,
                      std::string* error) {
  std::string text = csv::JoinNames(TripletColumns()) + "\n";
  for (const Triplet& triplet : triplets) {
    for (const std::string* name :
         {&triplet.target, &triplet.prev, &triplet.next}) {
      std::string name_error;
      if (!CheckFrameName(*name, &name_error)) {
        *error = path + ": triplet with target '" + triplet.target +
                 "': " + name_error;
        return false;
      }
    }
    text += csv::CsvLine({triplet.target, triplet.prev, triplet.next}) + "\n";
  }
  return WriteFileAtomically(path, text, error);
}

std::vector<Triplet> DefaultTriplets(const std::vector<FramePose>& frames) {
  std::vector<Triplet> triplets;
  for (size_t i = 1; i + 1 < frames.size(); ++i) {
    triplets.push_back(
        Triplet{frames[i].name, frames[i - 1].name, frames[i + 1].name});
  }
  return triplets;
}

}  // namespace fls3d
