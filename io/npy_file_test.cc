#include "io/npy_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class NpyFileTest : public TempDirTest {
 protected:
  // A hand-made .npy file: version 1.0, `header` padded to 64 bytes,
  // `data_bytes` bytes of data.
  std::string WriteNpy(const std::string& name, const std::string& header,
                       size_t data_bytes, int major = 1) {
    std::string padded = header;
    const size_t prefix = major == 1 ? 10 : 12;
    while ((prefix + padded.size() + 1) % 64 != 0) padded += ' ';
    padded += '\n';
    std::string bytes("\x93NUMPY", 6);
    bytes += static_cast<char>(major);
    bytes += static_cast<char>(0);
    bytes += static_cast<char>(padded.size() & 0xff);
    bytes += static_cast<char>(padded.size() >> 8);
    if (major != 1) bytes += std::string(2, '\0');
    bytes += padded;
    bytes += std::string(data_bytes, '\0');
    return WriteText(name, bytes);
  }

  std::string ReadError(const std::string& path, int rows = 0, int cols = 0) {
    Image array;
    std::string error;
    if (ReadNpyFloat32(path, rows, cols, &array, &error)) return "";
    EXPECT_TRUE(Contains(error, path));
    EXPECT_TRUE(IsOneLine(error));
    return error;
  }
};

TEST_F(NpyFileTest, RoundTripsIncludingNan) {
  Image array(3, 5);
  for (size_t i = 0; i < array.size(); ++i) {
    array.data()[i] = static_cast<float>(i) * 0.1f - 0.7f;
  }
  array(1, 2) = std::numeric_limits<float>::quiet_NaN();
  array(2, 4) = -std::numeric_limits<float>::infinity();
  array(0, 0) = std::numeric_limits<float>::denorm_min();
  const std::string path = Path("a.npy");
  std::string error;
  ASSERT_TRUE(WriteNpyFloat32(path, array, &error)) << error;
  Image read;
  ASSERT_TRUE(ReadNpyFloat32(path, 3, 5, &read, &error)) << error;
  ASSERT_EQ(read.rows(), 3);
  ASSERT_EQ(read.cols(), 5);
  EXPECT_EQ(std::memcmp(read.data(), array.data(), 4 * array.size()), 0);
  EXPECT_TRUE(std::isnan(read(1, 2)));
  EXPECT_EQ(Entries(dir_), std::vector<std::string>{"a.npy"});
}

// The layout NumPy itself reads: magic, version 1.0, a header padded so the
// data starts at a multiple of 64, little-endian float32 data.
TEST_F(NpyFileTest, WritesNumpyLayout) {
  Image array(2, 3, 1.0f);
  const std::string path = Path("a.npy");
  std::string error;
  ASSERT_TRUE(WriteNpyFloat32(path, array, &error)) << error;
  const std::string bytes = ReadText(path);
  ASSERT_EQ(bytes.size(), 128u + 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]) + 256 * bytes[9], 118);
  EXPECT_EQ(bytes.substr(10, 118).find(
                "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }"),
            0u);
  EXPECT_EQ(bytes[127], '\n');
  EXPECT_EQ(bytes.substr(128, 4), std::string("\x00\x00\x80\x3f", 4));
}

TEST_F(NpyFileTest, ReadsHandWrittenAndVersion2Headers) {
  Image array;
  std::string error;
  const std::string a = WriteNpy("a.npy",
                                 "{\"shape\":(2,3),\"fortran_order\":False,"
                                 "\"descr\":\"<f4\"}",
                                 24);
  ASSERT_TRUE(ReadNpyFloat32(a, 2, 3, &array, &error)) << error;
  EXPECT_EQ(array.rows(), 2);
  const std::string b = WriteNpy(
      "b.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (4L, 1L), }",
      16, 2);
  ASSERT_TRUE(ReadNpyFloat32(b, 0, 0, &array, &error)) << error;
  EXPECT_EQ(array.rows(), 4);
  EXPECT_EQ(array.cols(), 1);
}

TEST_F(NpyFileTest, MissingFile) {
  EXPECT_TRUE(Contains(ReadError(Path("none.npy")), "cannot open"));
}

TEST_F(NpyFileTest, BadMagic) {
  EXPECT_TRUE(Contains(ReadError(WriteText("a.npy", "PK\x03\x04 zip file")),
                       "not a .npy file"));
}

TEST_F(NpyFileTest, WrongDtype) {
  const std::string f8 = WriteNpy(
      "f8.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2), }",
      32);
  EXPECT_TRUE(Contains(ReadError(f8), "key 'descr': '<f8' is not '<f4'"));
  const std::string u1 = WriteNpy(
      "u1.npy", "{'descr': '|u1', 'fortran_order': False, 'shape': (2, 2), }",
      4);
  EXPECT_TRUE(Contains(ReadError(u1), "key 'descr': '|u1'"));
  const std::string big = WriteNpy(
      "be.npy", "{'descr': '>f4', 'fortran_order': False, 'shape': (2, 2), }",
      16);
  EXPECT_TRUE(Contains(ReadError(big), "key 'descr': '>f4'"));
}

TEST_F(NpyFileTest, FortranOrder) {
  const std::string path = WriteNpy(
      "a.npy", "{'descr': '<f4', 'fortran_order': True, 'shape': (2, 2), }",
      16);
  EXPECT_TRUE(Contains(ReadError(path), "key 'fortran_order': True"));
}

TEST_F(NpyFileTest, NotTwoDimensional) {
  const std::string path = WriteNpy(
      "a.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }", 16);
  EXPECT_TRUE(Contains(ReadError(path), "key 'shape': (4,) is not 2-D"));
  const std::string three = WriteNpy(
      "b.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 2), }",
      16);
  EXPECT_TRUE(Contains(ReadError(three), "key 'shape': (1, 2, 2)"));
}

TEST_F(NpyFileTest, ShapeDiffersFromExpected) {
  const std::string path = Path("a.npy");
  std::string error;
  ASSERT_TRUE(WriteNpyFloat32(path, Image(2, 3), &error)) << error;
  EXPECT_TRUE(
      Contains(ReadError(path, 3, 2), "key 'shape': (2, 3), expected (3, 2)"));
}

TEST_F(NpyFileTest, TruncatedData) {
  const std::string path = WriteNpy(
      "a.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }",
      23);
  EXPECT_TRUE(Contains(ReadError(path), "truncated data: 23 bytes"));
  const std::string longer = WriteNpy(
      "b.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }",
      28);
  EXPECT_TRUE(Contains(ReadError(longer), "trailing data: 28 bytes"));
}

TEST_F(NpyFileTest, TruncatedHeader) {
  const std::string path = Path("a.npy");
  std::string error;
  ASSERT_TRUE(WriteNpyFloat32(path, Image(2, 3), &error)) << error;
  const std::string cut = WriteText("cut.npy", ReadText(path).substr(0, 30));
  EXPECT_TRUE(Contains(ReadError(cut), "truncated .npy header"));
}

TEST_F(NpyFileTest, MalformedHeader) {
  EXPECT_TRUE(Contains(ReadError(WriteNpy("a.npy", "{'descr': '<f4'", 0)),
                       "malformed .npy header"));
  EXPECT_TRUE(Contains(
      ReadError(WriteNpy("b.npy", "{'descr': '<f4', 'shape': (1, 1)}", 4)),
      "missing key 'fortran_order'"));
}

// The fuzzer's find (fuzz/regressions/npy/): header text quoted in an error
// may hold newlines and control bytes; the message stays one line.
TEST_F(NpyFileTest, HeaderTextWithNewlinesIsQuotedOnOneLine) {
  const std::string shape = WriteNpy(
      "a.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (1,\n2,\n3)}",
      24);
  EXPECT_TRUE(Contains(ReadError(shape), "key 'shape': (1,\\n2,\\n3)"));
  const std::string descr = WriteNpy(
      "b.npy", "{'descr': '<f\n\x01', 'fortran_order': False, 'shape': (1, 1)}",
      4);
  EXPECT_TRUE(Contains(ReadError(descr), "'<f\\n\\x01' is not '<f4'"));
  const std::string key =
      WriteNpy("c.npy", "{('a',\n'b'): 1, 'descr': '<f4'}", 0);
  EXPECT_TRUE(Contains(ReadError(key), "dict key ('a',\\n'b') is not"));
}

}  // namespace
}  // namespace fls3d
