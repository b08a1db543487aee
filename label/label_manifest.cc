#include "label/label_manifest.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <sstream>

#include "io/atomic_file.h"
#include "io/csv_table.h"
#include "io/excerpt.h"
#include "util/check_error.h"

namespace fls3d {
namespace {

using check::Fail;
using csv::CsvField;
using csv::FormatDouble;

std::string NumberField(double value) {
  return value < 0.0 ? std::string() : FormatDouble(value);
}

// An empty field is an unknown number (-1).
bool ParseNumber(const std::string& field, const std::string& where,
                 double* value, std::string* error) {
  *value = -1.0;
  if (field.empty()) return true;
  const char* last = field.data() + field.size();
  const std::from_chars_result r = std::from_chars(field.data(), last, *value);
  if (r.ec != std::errc() || r.ptr != last || !std::isfinite(*value) ||
      *value < 0.0) {
    return Fail(error,
                where + ": '" + Excerpt(field) + "' is not a number >= 0");
  }
  return true;
}

bool ParseCount(const std::string& field, const std::string& where, int* value,
                std::string* error) {
  const char* last = field.data() + field.size();
  const std::from_chars_result r = std::from_chars(field.data(), last, *value);
  if (field.empty() || r.ec != std::errc() || r.ptr != last || *value < 0) {
    return Fail(error,
                where + ": '" + Excerpt(field) + "' is not an integer >= 0");
  }
  return true;
}

}  // namespace

const char* LabelStatusName(LabelStatus status) {
  switch (status) {
    case LabelStatus::kOk:
      return "ok";
    case LabelStatus::kDegenerate:
      return "degenerate";
    case LabelStatus::kUnexplained:
      return "unexplained";
    case LabelStatus::kNotConverged:
      return "not_converged";
    case LabelStatus::kFailed:
      return "failed";
  }
  return "failed";  // not reached: every enumerator is handled above
}

constexpr LabelStatus kAllLabelStatuses[] = {kLabelOk, kLabelDegenerate,
                                             kLabelUnexplained,
                                             kLabelNotConverged, kLabelFailed};

bool ParseLabelStatus(const std::string& name, LabelStatus* status) {
  for (LabelStatus s : kAllLabelStatuses) {
    if (name == LabelStatusName(s)) {
      *status = s;
      return true;
    }
  }
  return false;
}

std::string LabelStatusList() {
  std::string list;
  const size_t n = std::size(kAllLabelStatuses);
  for (size_t k = 0; k < n; ++k) {
    if (k > 0) list += k + 1 == n ? " or " : ", ";
    list += LabelStatusName(kAllLabelStatuses[k]);
  }
  return list;
}

const std::vector<std::string>& LabelManifestColumns() {
  static const std::vector<std::string> columns = {
      "index",      "frame",
      "status",     "image",
      "elevation",  "sigma",
      "mask",       "mask_npy",
      "report",     "observable_fraction",
      "final_cost", "num_training_pixels",
      "error"};
  return columns;
}

std::string LabelManifestCsv(const std::vector<LabelRecord>& records) {
  std::ostringstream s;
  s << csv::JoinNames(LabelManifestColumns()) << "\n";
  for (const LabelRecord& r : records) {
    s << r.index << "," << CsvField(r.frame) << "," << LabelStatusName(r.status)
      << "," << CsvField(r.image) << "," << CsvField(r.elevation) << ","
      << CsvField(r.sigma) << "," << CsvField(r.mask) << ","
      << CsvField(r.mask_npy) << "," << CsvField(r.report) << ","
      << NumberField(r.observable_fraction) << "," << NumberField(r.final_cost)
      << "," << r.num_training_pixels << "," << CsvField(r.error) << "\n";
  }
  return s.str();
}

bool ParseLabelManifest(const std::string& text, const std::string& path,
                        std::vector<LabelRecord>* records, std::string* error) {
  records->clear();
  std::vector<csv::CsvRow> rows;
  if (!csv::SplitCsvRecords(text, path, /*trim=*/false, &rows, error)) {
    return false;
  }
  if (rows.empty()) {
    return Fail(error, path + ": empty file, expected the header " +
                           csv::JoinNames(LabelManifestColumns()));
  }
  const std::vector<std::string>& header = rows[0].fields;
  std::vector<size_t> column;
  for (const std::string& name : LabelManifestColumns()) {
    size_t found = header.size();
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) found = i;
    }
    if (found == header.size()) {
      return Fail(error, path + ":" + std::to_string(rows[0].line) +
                             ": header is missing column '" + name + "'");
    }
    column.push_back(found);
  }
  for (size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string>& f = rows[r].fields;
    const std::string where = path + ":" + std::to_string(rows[r].line);
    if (f.size() != header.size()) {
      return Fail(error, where + ": expected " + std::to_string(header.size()) +
                             " fields, got " + std::to_string(f.size()));
    }
    auto field = [&](int k) -> const std::string& { return f[column[k]]; };
    LabelRecord record;
    if (!ParseCount(field(0), where + ": column 'index'", &record.index,
                    error)) {
      return false;
    }
    record.frame = field(1);
    if (!ParseLabelStatus(field(2), &record.status)) {
      return Fail(error, where + ": column 'status': '" + Excerpt(field(2)) +
                             "' is not " + LabelStatusList());
    }
    record.image = field(3);
    record.elevation = field(4);
    record.sigma = field(5);
    record.mask = field(6);
    record.mask_npy = field(7);
    record.report = field(8);
    if (!ParseNumber(field(9), where + ": column 'observable_fraction'",
                     &record.observable_fraction, error) ||
        !ParseNumber(field(10), where + ": column 'final_cost'",
                     &record.final_cost, error) ||
        !ParseCount(field(11), where + ": column 'num_training_pixels'",
                    &record.num_training_pixels, error)) {
      return false;
    }
    record.error = field(12);
    records->push_back(std::move(record));
  }
  return true;
}

bool ReadLabelManifest(const std::string& path,
                       std::vector<LabelRecord>* records, std::string* error) {
  std::string text;
  return ReadFileToString(path, &text, error) &&
         ParseLabelManifest(text, path, records, error);
}

bool WriteLabelManifest(const std::string& path,
                        const std::vector<LabelRecord>& records,
                        std::string* error) {
  return WriteFileAtomically(path, LabelManifestCsv(records), error);
}

std::string PathRelativeTo(const std::string& path, const std::string& base) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  const fs::path b = fs::weakly_canonical(fs::absolute(base, ec), ec);
  const fs::path relative = p.lexically_relative(b);
  if (ec || relative.empty()) return p.string();
  return relative.string();
}

LabelRecord RebaseLabelRecord(const LabelRecord& record,
                              const std::string& from, const std::string& to) {
  LabelRecord rebased = record;
  for (std::string* path :
       {&rebased.image, &rebased.elevation, &rebased.sigma, &rebased.mask,
        &rebased.mask_npy, &rebased.report}) {
    if (path->empty()) continue;
    const std::string resolved = std::filesystem::path(*path).is_absolute()
                                     ? *path
                                     : JoinPath(from, *path);
    *path = PathRelativeTo(resolved, to);
  }
  return rebased;
}

}  // namespace fls3d
