#include "io/surface_ply.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "io/atomic_file.h"
#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

SurfacePolylines TwoEdges() {
  SurfacePolylines s;
  s.vertices = {Eigen::Vector3f(2.0f, 0.0f, 0.1f),
                Eigen::Vector3f(2.5f, 0.1f, 0.0f),
                Eigen::Vector3f(3.0f, -0.2f, -0.1f)};
  s.edges = {{0, 1}, {1, 2}};
  return s;
}

class SurfacePlyTest : public TempDirTest {
 protected:
  // Writes `bytes`, reads them back, returns the error ("" = read).
  std::string ReadBack(const std::string& bytes) {
    std::string error;
    EXPECT_TRUE(WriteFileAtomically(Path("s.ply"), bytes, &error)) << error;
    SurfacePolylines s;
    if (ReadSurfacePly(Path("s.ply"), 10.0, &s, &error)) return "";
    EXPECT_NE(error.find("s.ply"), std::string::npos) << error;
    EXPECT_TRUE(IsOneLine(error));
    return error;
  }
};

TEST_F(SurfacePlyTest, RoundTripsBitExactly) {
  std::string error;
  const SurfacePolylines written = TwoEdges();
  ASSERT_TRUE(WriteSurfacePly(Path("s.ply"), written, &error)) << error;
  SurfacePolylines read;
  ASSERT_TRUE(ReadSurfacePly(Path("s.ply"), 10.0, &read, &error)) << error;
  EXPECT_EQ(read.vertices, written.vertices);
  EXPECT_EQ(read.edges, written.edges);
  // A standard header: 3 floats a vertex, 2 ints an edge.
  const std::string bytes = SurfacePlyBytes(written);
  EXPECT_NE(bytes.find("element vertex 3\nproperty float x\n"),
            std::string::npos);
  EXPECT_NE(bytes.find("element edge 2\nproperty int vertex1\n"),
            std::string::npos);
  EXPECT_EQ(bytes.size() - bytes.find("end_header\n") - 11, 3 * 12u + 2 * 8u);
}

TEST_F(SurfacePlyTest, BadFilesAreErrorsNamingTheField) {
  const std::string good = SurfacePlyBytes(TwoEdges());
  EXPECT_EQ(ReadBack(good), "");
  EXPECT_NE(ReadBack("ply\nformat ascii 1.0\n").find("binary"),
            std::string::npos);
  EXPECT_NE(ReadBack(good.substr(0, good.size() - 1)).find("bytes"),
            std::string::npos);
  std::string huge = good;
  huge.replace(huge.find("vertex 3"), 8, "vertex 99999999999");
  EXPECT_NE(ReadBack(huge).find("element vertex"), std::string::npos);
  std::string other = good;
  other.replace(other.find("property float y"), 16, "property uchar y");
  EXPECT_NE(ReadBack(other).find("property uchar y"), std::string::npos);
  // Edge 1 naming vertex 7 of 3.
  std::string bad_edge = good;
  const int32_t seven = 7;
  std::memcpy(&bad_edge[bad_edge.size() - 4], &seven, 4);
  EXPECT_NE(ReadBack(bad_edge).find("edge 1"), std::string::npos);
  // A vertex farther than the bound (10 m) or not finite.
  SurfacePolylines far = TwoEdges();
  far.vertices[2].x() = 11.0f;
  EXPECT_NE(ReadBack(SurfacePlyBytes(far)).find("vertex 2"), std::string::npos);
  far.vertices[2].x() = std::nanf("");
  EXPECT_NE(ReadBack(SurfacePlyBytes(far)).find("vertex 2"), std::string::npos);
  EXPECT_NE(ReadBack(good.substr(0, 60)).find("end_header"), std::string::npos);
}

}  // namespace
}  // namespace fls3d
