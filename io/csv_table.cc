#include "io/csv_table.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "io/excerpt.h"

namespace fls3d {
namespace csv {
namespace {

std::string Where(const std::string& path, int line) {
  return path + ":" + std::to_string(line);
}

// The index in `header` of column `name`, -1 when missing, -2 when twice.
int FindColumn(const std::vector<std::string>& header,
               const std::string& name) {
  int found = -1;
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] != name) continue;
    if (found >= 0) return -2;
    found = static_cast<int>(i);
  }
  return found;
}

bool ReadHeader(const CsvRow& row, const std::string& path,
                const std::vector<std::string>& required, CsvTable* table,
                std::string* error) {
  table->header = row.fields;
  for (const std::string& name : required) {
    const int found = FindColumn(row.fields, name);
    if (found == -2) {
      *error =
          Where(path, row.line) + ": header names column '" + name + "' twice";
      return false;
    }
    if (found < 0) {
      *error = Where(path, row.line) + ": header is missing column '" + name +
               "' (expected " + JoinNames(required) + ", got '" +
               Excerpt(JoinNames(row.fields)) + "')";
      return false;
    }
    table->column.push_back(found);
  }
  return true;
}

// std::to_chars's shortest round-trip form of a double or a float.
template <typename Real>
std::string ShortestText(Real value) {
  char buffer[64];
  const std::to_chars_result result =
      std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace

std::string Trim(const std::string& s) {
  const char* space = " \t";
  const size_t begin = s.find_first_not_of(space);
  if (begin == std::string::npos) return std::string();
  const size_t end = s.find_last_not_of(space);
  return s.substr(begin, end - begin + 1);
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) joined += ",";
    joined += names[i];
  }
  return joined;
}

bool SplitCsvRecords(const std::string& text, const std::string& path,
                     bool trim, std::vector<CsvRow>* rows, std::string* error) {
  rows->clear();
  CsvRow row;
  std::string field;
  // `quoted`: inside quotes now; `was_quoted`: this field had quotes (kept
  // as written, never trimmed); `started`: the field has content.
  bool quoted = false, was_quoted = false, started = false;
  int line = 1;
  row.line = 1;
  auto end_field = [&]() {
    row.fields.push_back(trim && !was_quoted ? Trim(field) : field);
    field.clear();
    was_quoted = started = false;
  };
  auto end_row = [&]() {
    end_field();
    const bool blank = row.fields.size() == 1 && row.fields[0].empty();
    if (!blank) rows->push_back(std::move(row));
    row = CsvRow();
  };
  size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    const bool space = c == ' ' || c == '\t';
    if (c == '"' && !was_quoted &&
        (!started ||
         (trim && field.find_first_not_of(" \t") == std::string::npos))) {
      field.clear();
      quoted = was_quoted = started = true;
    } else if (c == ',') {
      end_field();
    } else if (c == '\n') {
      end_row();
      row.line = ++line;
    } else if (c != '\r' && !(trim && was_quoted && space)) {
      field += c;  // (text after a closing quote is kept, leniently)
      started = true;
    }
  }
  if (quoted) {
    *error = Where(path, row.line) + ": unterminated quoted field";
    return false;
  }
  if (started || was_quoted || !row.fields.empty()) end_row();
  return true;
}

bool ParseCsvTable(const std::string& text, const std::string& path,
                   const std::vector<std::string>& required, CsvTable* table,
                   std::string* error) {
  table->header.clear();
  table->column.clear();
  table->rows.clear();
  std::vector<CsvRow> records;
  if (!SplitCsvRecords(text, path, /*trim=*/true, &records, error)) {
    return false;
  }
  if (records.empty()) {
    *error = path + ": empty file, expected the header " + JoinNames(required);
    return false;
  }
  if (!ReadHeader(records[0], path, required, table, error)) return false;
  for (size_t r = 1; r < records.size(); ++r) {
    CsvRow& row = records[r];
    if (row.fields.size() != table->header.size()) {
      *error = Where(path, row.line) + ": expected " +
               std::to_string(table->header.size()) + " fields (" +
               Excerpt(JoinNames(table->header)) + "), got " +
               std::to_string(row.fields.size()) + ": '" +
               Excerpt(JoinNames(row.fields)) + "'";
      return false;
    }
    table->rows.push_back(std::move(row));
  }
  return true;
}

bool ParseFiniteDouble(const std::string& field, const std::string& path,
                       int line, const std::string& column, double* value,
                       std::string* error) {
  const std::string prefix =
      Where(path, line) + ": column '" + column + "': '" + Excerpt(field) + "'";
  // from_chars rejects a leading '+', which some writers emit.
  const char* first = field.data();
  const char* last = field.data() + field.size();
  if (first != last && *first == '+') ++first;
  const std::from_chars_result result = std::from_chars(first, last, *value);
  if (field.empty() || result.ec == std::errc::invalid_argument ||
      result.ptr != last) {
    *error = prefix + " is not a number";
    return false;
  }
  if (result.ec == std::errc::result_out_of_range || !std::isfinite(*value)) {
    *error = prefix + " is not finite";
    return false;
  }
  return true;
}

std::string FormatDouble(double value) { return ShortestText(value); }

std::string FormatFloat(float value) { return ShortestText(value); }

std::string CsvField(const std::string& field) {
  if (field.find_first_of(",\"\r\n") == std::string::npos) return field;
  std::string quoted = "\"";
  for (char c : field) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string CsvLine(const std::vector<std::string>& fields) {
  std::string line;
  for (size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line += ",";
    line += CsvField(fields[i]);
  }
  return line;
}

}  // namespace csv
}  // namespace fls3d
