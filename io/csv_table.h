// Internal to io/: the small CSV dialect of frames.csv and triplets.csv
// (FORMAT.md). Comma-separated, no quoting, a header line naming the columns;
// fields are trimmed of spaces, CRLF line endings, a UTF-8 byte order mark
// and blank lines are tolerated. Columns are found by name, so extra columns
// are ignored. Errors read "path:line: ...".
#ifndef FLS3D_IO_CSV_TABLE_H_
#define FLS3D_IO_CSV_TABLE_H_

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <vector>

#include "io/excerpt.h"

namespace fls3d {
namespace csv_internal {

struct CsvRow {
  int line = 0;  // 1-based line number in the file
  std::vector<std::string> fields;
};

struct CsvTable {
  std::vector<std::string> header;
  std::vector<int> column;  // index in `header` of each required column
  std::vector<CsvRow> rows;
};

inline std::string Trim(const std::string& s) {
  const char* space = " \t";
  const size_t begin = s.find_first_not_of(space);
  if (begin == std::string::npos) return std::string();
  const size_t end = s.find_last_not_of(space);
  return s.substr(begin, end - begin + 1);
}

inline std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  size_t begin = 0;
  while (true) {
    const size_t comma = line.find(',', begin);
    fields.push_back(Trim(line.substr(begin, comma - begin)));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return fields;
}

inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) joined += ",";
    joined += names[i];
  }
  return joined;
}

// Parses `text` (the contents of `path`) into a header and rows, checking
// that every name of `required` is a header column (once) and that every row
// has as many fields as the header.
inline bool ParseCsvTable(const std::string& text, const std::string& path,
                          const std::vector<std::string>& required,
                          CsvTable* table, std::string* error) {
  table->header.clear();
  table->column.clear();
  table->rows.clear();
  bool have_header = false;
  int line_number = 0;
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) {
      line.erase(0, 3);
    }
    if (Trim(line).empty()) continue;
    std::vector<std::string> fields = SplitFields(line);
    if (!have_header) {
      have_header = true;
      table->header = fields;
      for (const std::string& name : required) {
        int found = -1;
        for (size_t i = 0; i < fields.size(); ++i) {
          if (fields[i] != name) continue;
          if (found >= 0) {
            *error = path + ":" + std::to_string(line_number) +
                     ": header names column '" + name + "' twice";
            return false;
          }
          found = static_cast<int>(i);
        }
        if (found < 0) {
          *error = path + ":" + std::to_string(line_number) +
                   ": header is missing column '" + name + "' (expected " +
                   JoinNames(required) + ", got '" + Excerpt(Trim(line)) + "')";
          return false;
        }
        table->column.push_back(found);
      }
      continue;
    }
    if (fields.size() != table->header.size()) {
      *error = path + ":" + std::to_string(line_number) + ": expected " +
               std::to_string(table->header.size()) + " fields (" +
               JoinNames(table->header) + "), got " +
               std::to_string(fields.size()) + ": '" + Excerpt(line) + "'";
      return false;
    }
    table->rows.push_back(CsvRow{line_number, std::move(fields)});
  }
  if (!have_header) {
    *error = path + ": empty file, expected the header " + JoinNames(required);
    return false;
  }
  return true;
}

// A finite double, locale-independent; errors read
// "path:line: column 'c': 'v' is not a number" (or "is not finite").
inline bool ParseFiniteDouble(const std::string& field, const std::string& path,
                              int line, const std::string& column,
                              double* value, std::string* error) {
  const std::string prefix = path + ":" + std::to_string(line) + ": column '" +
                             column + "': '" + Excerpt(field) + "'";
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

// The shortest decimal text that reads back as exactly `value`.
inline std::string FormatDouble(double value) {
  char buffer[64];
  const std::to_chars_result result =
      std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

}  // namespace csv_internal
}  // namespace fls3d

#endif  // FLS3D_IO_CSV_TABLE_H_
