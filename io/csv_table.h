// The one CSV module of fls3d (RFC 4180): frames.csv and triplets.csv
// (FORMAT.md), the label manifest, the ARIS beam tables and frame list,
// filter.csv and the eval tables all read and write through it.
//
// Reading: fields are separated by commas; a field may be quoted ("a,b",
// "say ""hi""", line breaks inside), CRLF line endings, a UTF-8 byte order
// mark and blank lines are tolerated. ParseCsvTable adds a header line naming
// the columns (found by name, so extra columns are ignored) and trims
// unquoted fields of spaces. Errors read "path:line: ...".
// Writing: CsvField quotes a field only when it must (a comma, a quote or a
// line break in it), so that plain fields stay as they were.
#ifndef FLS3D_IO_CSV_TABLE_H_
#define FLS3D_IO_CSV_TABLE_H_

#include <string>
#include <vector>

namespace fls3d {
namespace csv {

struct CsvRow {
  int line = 0;  // 1-based line number in the file where the record starts
  std::vector<std::string> fields;
};

struct CsvTable {
  std::vector<std::string> header;
  std::vector<int> column;  // index in `header` of each required column
  std::vector<CsvRow> rows;
};

// Spaces and tabs off both ends.
std::string Trim(const std::string& s);

// The names joined by commas (for messages and unquoted headers).
std::string JoinNames(const std::vector<std::string>& names);

// Splits RFC 4180 `text` (the contents of `path`) into records; blank lines
// are skipped. With `trim`, unquoted fields lose surrounding spaces. False
// with "path:line: unterminated quoted field" on a quote left open.
bool SplitCsvRecords(const std::string& text, const std::string& path,
                     bool trim, std::vector<CsvRow>* rows, std::string* error);

// Parses `text` (the contents of `path`) into a header and rows, checking
// that every name of `required` is a header column (once) and that every row
// has as many fields as the header.
bool ParseCsvTable(const std::string& text, const std::string& path,
                   const std::vector<std::string>& required, CsvTable* table,
                   std::string* error);

// A finite double, locale-independent; errors read
// "path:line: column 'c': 'v' is not a number" (or "is not finite").
bool ParseFiniteDouble(const std::string& field, const std::string& path,
                       int line, const std::string& column, double* value,
                       std::string* error);

// The shortest decimal text that reads back as exactly `value` ("nan" for
// NaN), as a double or as a float (fields recorded in single precision).
std::string FormatDouble(double value);
std::string FormatFloat(float value);

// `field` as one CSV field: unchanged unless it holds a comma, a quote or a
// line break, then quoted with its quotes doubled.
std::string CsvField(const std::string& field);

// The fields as one CSV line (each through CsvField), without a line break.
std::string CsvLine(const std::vector<std::string>& fields);

}  // namespace csv
}  // namespace fls3d

#endif  // FLS3D_IO_CSV_TABLE_H_
