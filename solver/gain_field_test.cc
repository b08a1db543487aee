#include "solver/gain_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace fls3d {
namespace {

// A known gain on textured samples, a fifth of them spoiled: warped outside
// the source's signal (x = 0) or misregistered (random x). The node ratios
// are local averages of the field (a smoothed field, exact for a constant
// one) shrunk slightly towards 1 by the prior.
TEST(GainFieldTest, RecoversTheGainDespiteOutliers) {
  const int rows = 200, cols = 60;
  auto truth = [&](double i) { return 1.3 - 0.2 * i / (rows - 1); };
  std::mt19937 random(5);
  std::uniform_real_distribution<double> texture(0.1, 0.9);
  auto make = [&](bool ramp) {
    std::vector<GainSample> samples;
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        const double g = ramp ? truth(i) : 1.25;
        const double x = texture(random);
        GainSample s{static_cast<float>(i), static_cast<float>(j),
                     static_cast<float>(g * x), static_cast<float>(x)};
        const int kind = (i * cols + j) % 10;
        if (kind == 0) s.warped = 0.0f;                    // outside the signal
        if (kind == 1) s.warped = float(texture(random));  // misregistered
        samples.push_back(s);
      }
    }
    return samples;
  };
  GainFieldOptions options;
  options.range_nodes = 3;
  options.azimuth_nodes = 2;
  options.prior_samples = 20;  // the prior has its own test
  GainField field(options, rows, cols);
  const std::vector<GainSample> constant = make(false);
  field.Fit(constant);
  for (double g : field.node_gains()) {
    EXPECT_NEAR(g, 1.25, 0.03);
    EXPECT_LE(g, 1.25 + 1e-6);  // shrunk towards 1, never beyond
  }
  // Without the robust passes and the signal threshold the spoiled samples
  // pull it off.
  GainFieldOptions naive_options = options;
  naive_options.robust_passes = 1;
  naive_options.min_intensity = 0.0;
  GainField naive(naive_options, rows, cols);
  naive.Fit(constant);
  EXPECT_GT(std::abs(naive.Gain(100, 30) - 1.25), 0.05);
  // A ramp in range: the field follows it (smoothed by the node averages).
  field.Fit(make(true));
  EXPECT_GT(field.Gain(0, 30) - field.Gain(rows - 1, 30), 0.1);
  EXPECT_NEAR(field.Gain(rows / 2, 30), truth(rows / 2), 0.03);
}

TEST(GainFieldTest, PriorKeepsNodesWithoutSignalAtOne) {
  GainFieldOptions options;
  GainField field(options, 100, 40);
  // Signal only in the first rows, gain 1.5 there.
  std::vector<GainSample> samples;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 40; ++j) {
      samples.push_back({float(i), float(j), 0.75f, 0.5f});
    }
  }
  field.Fit(samples);
  EXPECT_NEAR(field.Gain(99, 20), 1.0, 1e-9);
  EXPECT_GT(field.Gain(0, 20), 1.2);
  EXPECT_LT(field.Gain(0, 20), 1.5);  // shrunk towards 1 by the prior
  field.Fit({});
  EXPECT_EQ(field.Gain(0, 0), 1.0);
}

// Samples whose log ratio is a known beam pattern, a per-source gain and
// speckle-like noise, a tenth of them spoiled: the fit finds c1 and c2
// (the offsets absorb the gains); with no beam it stays near 0; the prior
// pulls c towards 0 when the data hold no information on it.
TEST(GainFieldTest, BeamPatternFitRecoversTheCoefficients) {
  const double h = 0.12;  // half aperture [rad]
  BeamPattern truth;
  truth.half_aperture_rad = h;
  truth.c1 = 0.4;
  truth.c2 = -2.0;
  std::mt19937 random(3);
  std::uniform_real_distribution<double> elevation(-h, h), texture(0.1, 0.9),
      step(-0.02, 0.02);
  std::normal_distribution<double> noise(0.0, 0.05);
  auto make = [&](const BeamPattern& beam) {
    std::vector<BeamSample> samples;
    for (int k = 0; k < 20000; ++k) {
      const int source = k % 2;
      const double phi_t = elevation(random);
      const double phi_s = phi_t + step(random);
      const double x = texture(random);
      double y = (source == 0 ? 1.1 : 0.9) * beam.Ratio(phi_t, phi_s) * x *
                 std::exp(noise(random));
      if (k % 10 == 3) y = texture(random);  // misregistered
      samples.push_back({source, static_cast<float>(k % 100),
                         static_cast<float>(k / 100 % 50),
                         static_cast<float>(y), static_cast<float>(x),
                         static_cast<float>(phi_t), static_cast<float>(phi_s)});
    }
    return samples;
  };
  GainFieldOptions options;
  const BeamPattern fit = FitBeamPattern(options, h, 100, 50, 2, make(truth));
  EXPECT_NEAR(fit.c1, truth.c1, 0.1);
  EXPECT_NEAR(fit.c2, truth.c2, 0.2);
  EXPECT_NEAR(fit.half_aperture_rad, h, 1e-15);
  BeamPattern none;
  none.half_aperture_rad = h;
  const BeamPattern flat = FitBeamPattern(options, h, 100, 50, 2, make(none));
  EXPECT_LT(std::abs(flat.c1), 0.1);
  EXPECT_LT(std::abs(flat.c2), 0.2);
  // No elevation change between the views: nothing to estimate, c = 0.
  std::vector<BeamSample> still = make(truth);
  for (BeamSample& s : still) s.source_elevation_rad = s.target_elevation_rad;
  const BeamPattern prior = FitBeamPattern(options, h, 100, 50, 2, still);
  EXPECT_NEAR(prior.c1, 0.0, 1e-6);
  EXPECT_NEAR(prior.c2, 0.0, 1e-6);
  EXPECT_TRUE(FitBeamPattern(options, h, 100, 50, 2, {}).identity());
  // Elevations drawn per sample have no spatial structure, so their
  // smoothed instruments are weak: least squares, as without them.
  ASSERT_GT(options.beam_regressor_smoothing_px, 0.0);
  GainFieldOptions plain = options;
  plain.beam_regressor_smoothing_px = 0.0;
  const std::vector<BeamSample> same = make(truth);
  const BeamPattern instrumented = FitBeamPattern(options, h, 100, 50, 2, same);
  const BeamPattern least_squares = FitBeamPattern(plain, h, 100, 50, 2, same);
  EXPECT_EQ(instrumented.c1, least_squares.c1);
  EXPECT_EQ(instrumented.c2, least_squares.c2);
}

// log b is held concave (a main lobe): samples of an anti-lobe (c2 > 0,
// brighter towards the aperture's edges) give c2 = 0, not the anti-lobe.
// And a beam too weak against the noise to explain 5% of the residual
// variance is the identity, while the same beam under little noise is
// found.
TEST(GainFieldTest, BeamFitIsAConcaveLobeThatExplainsEnough) {
  const double h = 0.12;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> elevation(-h, h), texture(0.1, 0.9),
      step(-0.02, 0.02);
  auto make = [&](double c1, double c2, double noise_sd) {
    BeamPattern beam;
    beam.half_aperture_rad = h;
    beam.c1 = c1;
    beam.c2 = c2;
    std::normal_distribution<double> noise(0.0, noise_sd);
    std::vector<BeamSample> samples;
    for (int k = 0; k < 20000; ++k) {
      const double phi_t = elevation(random);
      const double phi_s = phi_t + step(random);
      const double x = texture(random);
      const double y = beam.Ratio(phi_t, phi_s) * x * std::exp(noise(random));
      samples.push_back({k % 2, static_cast<float>(k % 100),
                         static_cast<float>(k / 100 % 50),
                         static_cast<float>(y), static_cast<float>(x),
                         static_cast<float>(phi_t), static_cast<float>(phi_s)});
    }
    return samples;
  };
  GainFieldOptions options;
  const BeamPattern anti =
      FitBeamPattern(options, h, 100, 50, 2, make(0.4, 2.0, 0.05));
  EXPECT_EQ(anti.c2, 0.0) << anti.c1;
  // c2 Δ(u²) has an RMS of ~0.1 · 0.2 = 0.02 against noise of 0.3 (a
  // share of ~0.5%) or 0.01 (~400%).
  const BeamPattern weak =
      FitBeamPattern(options, h, 100, 50, 2, make(0.0, -0.1, 0.3));
  EXPECT_TRUE(weak.identity()) << weak.c1 << " " << weak.c2;
  const BeamPattern clear =
      FitBeamPattern(options, h, 100, 50, 2, make(0.0, -0.1, 0.01));
  EXPECT_NEAR(clear.c2, -0.1, 0.03);
  options.beam_min_explained_share = 0.0;
  EXPECT_FALSE(
      FitBeamPattern(options, h, 100, 50, 2, make(0.0, -0.1, 0.3)).identity());
}

// Regression dilution: the map's pixel noise in the elevations the beam
// is regressed on shrinks a least-squares c2 towards 0 (here to about a
// quarter); instrumented by the elevations smoothed over the grid it is
// back. And where the true elevations have structure finer than the
// smoothing (a ridge every 8 columns) and the map is exact, the
// instruments do not bias it (the smoothed elevations used as regressors
// would, by about +13% here: their variance shrinks more than their
// covariance with the true ones).
TEST(GainFieldTest, SmoothedInstrumentsUndoTheNoisyMapsAttenuation) {
  const double h = 0.12;
  const int rows = 120, cols = 60;
  BeamPattern truth;
  truth.half_aperture_rad = h;
  truth.c2 = -2.0;
  std::mt19937 random(11);
  std::uniform_real_distribution<double> texture(0.1, 0.9);
  std::normal_distribution<double> map_noise(0.0, 0.5 * h), speckle(0.0, 0.05);
  auto make = [&](double noise_scale, double ramp, double ridge_rad) {
    std::vector<BeamSample> samples;
    for (int source = 0; source < 2; ++source) {
      for (int i = 0; i < rows; ++i) {
        for (int j = 0; j < cols; ++j) {
          // A seabed across the aperture; the source sees it 0.02 rad
          // higher or lower (a heave), the map off by independent noise.
          const double phi_t = h * (2.0 * i / (rows - 1) - 1.0) * ramp +
                               (j % 8 < 4 ? ridge_rad : -ridge_rad);
          const double phi_s = phi_t + (source == 0 ? 0.02 : -0.02);
          const double x = texture(random);
          const double y =
              truth.Ratio(phi_t, phi_s) * x * std::exp(speckle(random));
          const double e = noise_scale * map_noise(random);
          samples.push_back(
              {source, static_cast<float>(i), static_cast<float>(j),
               static_cast<float>(y), static_cast<float>(x),
               static_cast<float>(phi_t + e), static_cast<float>(phi_s + e)});
        }
      }
    }
    return samples;
  };
  GainFieldOptions options;
  options.beam_regressor_smoothing_px = 0.0;
  const std::vector<BeamSample> noisy = make(1.0, 0.8, 0.0);
  const BeamPattern raw = FitBeamPattern(options, h, rows, cols, 2, noisy);
  EXPECT_GT(raw.c2, -1.6) << "not attenuated: " << raw.c2;
  options.beam_regressor_smoothing_px = 4.0;
  const BeamPattern smooth = FitBeamPattern(options, h, rows, cols, 2, noisy);
  EXPECT_NEAR(smooth.c2, truth.c2, 0.2) << "raw " << raw.c2;
  const BeamPattern ridged =
      FitBeamPattern(options, h, rows, cols, 2, make(0.0, 0.3, 0.5 * h));
  EXPECT_NEAR(ridged.c2, truth.c2, 0.1);
  options.beam_regressor_smoothing_px = -1.0;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("beam_regressor_smoothing_px = -1"), std::string::npos)
      << error;
}

TEST(GainFieldTest, CheckNamesTheField) {
  GainFieldOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error));
  options.prior_samples = -1.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("prior_samples"), std::string::npos);
  options = GainFieldOptions();
  options.robust_passes = 0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("robust_passes"), std::string::npos);
  options = GainFieldOptions();
  options.beam_prior_sd = 0.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("beam_prior_sd"), std::string::npos);
  options = GainFieldOptions();
  options.beam_min_explained_share = 1.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("beam_min_explained_share"), std::string::npos);
}

}  // namespace
}  // namespace fls3d
