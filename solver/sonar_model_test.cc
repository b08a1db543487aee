#include "solver/sonar_model.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace fls3d {
namespace {

// Reads the center_deg column of an ARIS beam table (beam,center_deg,...).
std::vector<double> ReadBeamCentres(const std::string& file) {
  std::ifstream in(std::string(FLS3D_TEST_DATA_DIR) + "/aris/" + file);
  EXPECT_TRUE(in.good()) << file;
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> centres;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream s(line);
    std::string beam, centre;
    std::getline(s, beam, ',');
    std::getline(s, centre, ',');
    centres.push_back(std::stod(centre));
  }
  return centres;
}

TEST(SonarGeometryTest, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(SonarGeometry().Check(&error)) << error;
}

TEST(SonarGeometryTest, CheckNamesTheBadField) {
  struct Case {
    void (*mutate)(SonarGeometry*);
    const char* field;
  };
  const Case cases[] = {
      {[](SonarGeometry* g) { g->range_min_m = 0.0; }, "range_min_m"},
      {[](SonarGeometry* g) { g->range_max_m = 1.0; }, "range_max_m"},
      {[](SonarGeometry* g) { g->num_range_bins = 1; }, "num_range_bins"},
      {[](SonarGeometry* g) { g->num_beams = 0; }, "num_beams"},
      {[](SonarGeometry* g) { g->azimuth_fov_deg = 180.0; }, "azimuth_fov_deg"},
      {[](SonarGeometry* g) { g->elevation_aperture_deg = -1; },
       "elevation_aperture_deg"},
      {[](SonarGeometry* g) {
         g->beam_angles_deg = {1.0, 2.0};
       },
       "beam_angles_deg"},
      {[](SonarGeometry* g) {
         g->num_beams = 3;
         g->beam_angles_deg = {-1.0, 1.0, 0.5};
       },
       "strictly increasing"},
      {[](SonarGeometry* g) { g->range_min_m = std::nan(""); }, "range_min_m"},
      // Issue 21, cases 7 and 18: sizes bounded before anything is
      // allocated; beam centres inside the field of view.
      {[](SonarGeometry* g) { g->num_range_bins = 1000000000; },
       "num_range_bins = 1000000000 must be in [2, 16384]"},
      {[](SonarGeometry* g) { g->num_beams = 5000; }, "num_beams"},
      {[](SonarGeometry* g) {
         g->num_range_bins = 16384;
         g->num_beams = 4096;
       },
       "must be <= 4194304 pixels"},
      {[](SonarGeometry* g) {
         g->num_beams = 2;
         g->beam_angles_deg = {-10.0, 15.5};  // fov 30: at most 15
       },
       "beam_angles_deg[1] = 15.5 must be within +-azimuth_fov_deg/2 = 15"},
  };
  for (const Case& c : cases) {
    SonarGeometry geometry;
    c.mutate(&geometry);
    std::string error;
    EXPECT_FALSE(geometry.Check(&error)) << c.field;
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
  }
}

TEST(SonarModelTest, PixelCentreConventionOfFormatMd) {
  SonarGeometry g;
  g.range_min_m = 1.0;
  g.range_max_m = 5.0;
  g.num_range_bins = 4;
  g.num_beams = 3;
  g.azimuth_fov_deg = 30.0;
  const SonarModel sonar(g);
  EXPECT_DOUBLE_EQ(sonar.range_resolution_m(), 1.0);
  EXPECT_DOUBLE_EQ(sonar.RangeOfRow(0.0), 1.5);  // r_0 = min + 0.5 Δr
  EXPECT_DOUBLE_EQ(sonar.RangeOfRow(3.0), 4.5);
  EXPECT_DOUBLE_EQ(sonar.RangeOfRow(-0.5), 1.0);  // fan edge
  EXPECT_DOUBLE_EQ(sonar.RangeOfRow(3.5), 5.0);
  // θ_j = -fov/2 + (j + 0.5) Δθ with Δθ = 10°.
  EXPECT_NEAR(sonar.AzimuthOfCol(0.0), DegToRad(-10.0), 1e-15);
  EXPECT_NEAR(sonar.AzimuthOfCol(1.0), 0.0, 1e-15);
  EXPECT_NEAR(sonar.AzimuthOfCol(2.0), DegToRad(10.0), 1e-15);
  EXPECT_NEAR(sonar.min_azimuth_rad(), DegToRad(-15.0), 1e-15);
  EXPECT_NEAR(sonar.max_azimuth_rad(), DegToRad(15.0), 1e-15);
  EXPECT_NEAR(sonar.max_elevation_rad(), DegToRad(7.0), 1e-15);
  EXPECT_TRUE(sonar.InImage(-0.5, -0.5));
  EXPECT_TRUE(sonar.InImage(3.5, 2.5));
  EXPECT_FALSE(sonar.InImage(3.51, 1.0));
  EXPECT_FALSE(sonar.InImage(1.0, -0.51));
}

void ExpectPixelRoundTrips(const SonarModel& sonar) {
  for (double row = -0.5; row <= sonar.rows() - 0.5; row += 0.37) {
    EXPECT_NEAR(sonar.RowOfRange(sonar.RangeOfRow(row)), row, 1e-9);
  }
  for (double col = -0.5; col <= sonar.cols() - 0.5; col += 0.113) {
    const double azimuth = sonar.AzimuthOfCol(col);
    EXPECT_NEAR(sonar.ColOfAzimuth(azimuth), col, 1e-9) << col;
  }
  // Beam centres map to integer columns exactly.
  for (int j = 0; j < sonar.cols(); ++j) {
    EXPECT_NEAR(sonar.AzimuthOfCol(static_cast<double>(j)),
                sonar.beam_azimuths_rad()[j], 1e-15);
    EXPECT_NEAR(sonar.ColOfAzimuth(sonar.beam_azimuths_rad()[j]), j, 1e-9);
  }
  // Monotone: the column increases strictly with the azimuth.
  double previous = -1e9;
  for (double a = sonar.min_azimuth_rad(); a <= sonar.max_azimuth_rad();
       a += 1e-4) {
    const double col = sonar.ColOfAzimuth(a);
    EXPECT_GT(col, previous);
    previous = col;
  }
}

// The warp's tables and its aperture test without atan2 (inverse_warp.h).
TEST(SonarModelTest, BeamTablesAndPointApertureTest) {
  SonarGeometry g;
  g.num_beams = 16;
  g.elevation_aperture_deg = 20.0;
  const SonarModel sonar(g);
  for (int j = 0; j < sonar.cols(); ++j) {
    EXPECT_DOUBLE_EQ(sonar.beam_cos(j), std::cos(sonar.beam_azimuths_rad()[j]));
    EXPECT_DOUBLE_EQ(sonar.beam_sin(j), std::sin(sonar.beam_azimuths_rad()[j]));
  }
  for (double phi_deg = -15.0; phi_deg <= 15.0; phi_deg += 0.5) {
    if (std::abs(std::abs(phi_deg) - 10.0) < 1e-9) continue;  // the edge
    const Eigen::Vector3d p =
        PointFromPolar(3.0, DegToRad(7.0), DegToRad(phi_deg));
    EXPECT_EQ(sonar.PointInAperture(p.x(), p.y(), p.z()),
              std::abs(phi_deg) < 10.0)
        << phi_deg;
  }
}

TEST(SonarModelTest, PixelRoundTripUniform) {
  ExpectPixelRoundTrips(SonarModel(SonarGeometry()));
}

TEST(SonarModelTest, PixelRoundTripAris3000BeamTable) {
  SonarGeometry g;
  g.beam_angles_deg = ReadBeamCentres("beam_angles_ARIS3000_128.csv");
  ASSERT_EQ(g.beam_angles_deg.size(), 128u);
  // The table's outer beam edges (aris/aris_beam_table_test.cc): its outer
  // centres (+-15.007 deg) lie outside the nominal 30 deg field of view.
  g.azimuth_fov_deg = 15.1306 + 15.1218;
  const SonarModel sonar(g);
  ExpectPixelRoundTrips(sonar);
  // Non-uniform: the table's spacing varies, and the model follows it.
  const auto& a = sonar.beam_azimuths_rad();
  EXPECT_GT(std::abs((a[1] - a[0]) - (a[64] - a[63])), 1e-5);
}

TEST(SonarModelTest, PixelRoundTripAris1800BeamTable) {
  SonarGeometry g;
  g.beam_angles_deg = ReadBeamCentres("beam_angles_ARIS1800_1200_48.csv");
  g.num_beams = static_cast<int>(g.beam_angles_deg.size());
  ASSERT_EQ(g.num_beams, 48);
  ExpectPixelRoundTrips(SonarModel(g));
}

TEST(ProjectionTest, Eq3MatchesTheFormula) {
  const double r = 3.5, theta = DegToRad(10.0), phi = DegToRad(-4.0);
  const Eigen::Vector3d p = PointFromPolar(r, theta, phi);
  EXPECT_DOUBLE_EQ(p.x(), r * std::cos(phi) * std::cos(theta));
  EXPECT_DOUBLE_EQ(p.y(), r * std::cos(phi) * std::sin(theta));
  EXPECT_DOUBLE_EQ(p.z(), r * std::sin(phi));
  // Eq. 5: the pixel position s = [I 0] p / cosφ = (r cosθ, r sinθ).
  EXPECT_NEAR(p.x() / std::cos(phi), r * std::cos(theta), 1e-15);
  EXPECT_NEAR(p.y() / std::cos(phi), r * std::sin(theta), 1e-15);
}

TEST(ProjectionTest, RoundTripOverTheWholeFan) {
  const SonarModel sonar{SonarGeometry()};
  const double bound = sonar.max_elevation_rad();
  for (int i = 0; i < sonar.rows(); i += 7) {
    for (int j = 0; j < sonar.cols(); j += 3) {
      for (double phi = -bound; phi <= bound; phi += bound / 8) {
        const double r = sonar.RangeOfRow(static_cast<double>(i));
        const double theta = sonar.AzimuthOfCol(static_cast<double>(j));
        double r2, theta2, phi2;
        PolarFromPoint(PointFromPolar(r, theta, phi), &r2, &theta2, &phi2);
        ASSERT_NEAR(r2, r, 1e-12);
        ASSERT_NEAR(theta2, theta, 1e-12);
        ASSERT_NEAR(phi2, phi, 1e-12);
        ASSERT_NEAR(sonar.RowOfRange(r2), i, 1e-9);
        ASSERT_NEAR(sonar.ColOfAzimuth(theta2), j, 1e-9);
      }
    }
  }
}

}  // namespace
}  // namespace fls3d
