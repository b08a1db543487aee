#include "io/csv_table.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace fls3d {
namespace csv {
namespace {

TEST(CsvTableTest, QuotedFieldsHoldCommasQuotesAndLineBreaks) {
  const std::string text =
      "\xEF\xBB\xBF"
      "name,note\r\n"
      "a,\"x, y\"\r\n"
      "\r\n"
      "\"b\",\"say \"\"hi\"\"\"\n"
      "c,\"two\nlines\"\n"
      "d,last";
  std::vector<CsvRow> rows;
  std::string error;
  ASSERT_TRUE(SplitCsvRecords(text, "t.csv", false, &rows, &error)) << error;
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"name", "note"}));
  EXPECT_EQ(rows[1].fields, (std::vector<std::string>{"a", "x, y"}));
  EXPECT_EQ(rows[2].fields, (std::vector<std::string>{"b", "say \"hi\""}));
  EXPECT_EQ(rows[2].line, 4);
  EXPECT_EQ(rows[3].fields, (std::vector<std::string>{"c", "two\nlines"}));
  EXPECT_EQ(rows[4].line, 7);  // after the record spanning lines 5-6
  EXPECT_EQ(rows[4].fields, (std::vector<std::string>{"d", "last"}));
}

TEST(CsvTableTest, TrimsOnlyUnquotedFields) {
  std::vector<CsvRow> rows;
  std::string error;
  ASSERT_TRUE(
      SplitCsvRecords(" a , \" b \" ,c\n  \n", "t.csv", true, &rows, &error))
      << error;
  ASSERT_EQ(rows.size(), 1u);  // the line of spaces is blank
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"a", " b ", "c"}));
}

TEST(CsvTableTest, UnterminatedQuoteNamesItsLine) {
  std::vector<CsvRow> rows;
  std::string error;
  EXPECT_FALSE(
      SplitCsvRecords("a,b\n1,\"open\n", "t.csv", false, &rows, &error));
  EXPECT_EQ(error, "t.csv:2: unterminated quoted field");
}

TEST(CsvTableTest, WrittenFieldsReadBackUnchanged) {
  const std::vector<std::string> fields = {
      "plain", "with,comma", "with \"quote\"", "two\nlines", "", " spaced "};
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  std::vector<CsvRow> rows;
  std::string error;
  ASSERT_TRUE(
      SplitCsvRecords(CsvLine(fields) + "\n", "t.csv", false, &rows, &error))
      << error;
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].fields, fields);
}

TEST(CsvTableTest, TableFindsColumnsByNameAndChecksFieldCounts) {
  CsvTable table;
  std::string error;
  ASSERT_TRUE(ParseCsvTable("x,name,y\n1,\"a,b\",2\n", "t.csv", {"y", "name"},
                            &table, &error))
      << error;
  EXPECT_EQ(table.column, (std::vector<int>{2, 1}));
  ASSERT_EQ(table.rows.size(), 1u);
  EXPECT_EQ(table.rows[0].fields[1], "a,b");
  EXPECT_FALSE(ParseCsvTable("name\na,b\n", "t.csv", {"name"}, &table, &error));
  EXPECT_EQ(error.rfind("t.csv:2: expected 1 fields", 0), 0u) << error;
  EXPECT_FALSE(ParseCsvTable("name,name\n", "t.csv", {"name"}, &table, &error));
  EXPECT_EQ(error, "t.csv:1: header names column 'name' twice");
  EXPECT_FALSE(ParseCsvTable("\n\n", "t.csv", {"name"}, &table, &error));
  EXPECT_EQ(error, "t.csv: empty file, expected the header name");
}

// A quoted header name may hold a line break; the field-count error that
// lists the header must still be one line (found by fuzz/frames_csv_fuzzer).
TEST(CsvTableTest, FieldCountErrorEscapesTheHeaderNames) {
  CsvTable table;
  std::string error;
  EXPECT_FALSE(ParseCsvTable("name,\"two\nlines\"\na\n", "t.csv", {"name"},
                             &table, &error));
  EXPECT_EQ(error, "t.csv:3: expected 2 fields (name,two\\nlines), got 1: 'a'");
}

}  // namespace
}  // namespace csv
}  // namespace fls3d
