// Image-free observability of elevation under a motion (the paper's
// Section III as a number and a verdict): how far, in pixels, the motion
// field of Eq. 9 moves a pixel's displacement when its elevation sweeps the
// aperture. No image is needed; a motion that fails here cannot teach
// elevation whatever the scene.
//
// Per fan point (r, θ) and elevation φ, the pixel sensitivity
//     ∂(row, col)/∂φ = (∂ṙ/∂φ / Δr,  r ∂θ̇/∂φ / (r Δθ_local))   [px per rad]
// with the radial and tangential parts of Eq. 9's ∂(ẋ_s, ẏ_s)/∂φ
// (MotionFieldElevationSensitivity, exact in φ by a ceres::Jet):
//     ∂ṙ/∂φ = cosθ ∂ẋ_s/∂φ + sinθ ∂ẏ_s/∂φ,
//     r ∂θ̇/∂φ = −sinθ ∂ẋ_s/∂φ + cosθ ∂ẏ_s/∂φ,
// Δr the range resolution ρ and Δθ_local the beam spacing at θ (beam tables
// are not uniform). Eq. 9 is first order in the motion (one frame's twist).
//
// The aperture displacement. At each (r, θ), D = |mean over φ ∈ aperture of
// ∂(row, col)/∂φ| × aperture [px]: the net displacement change when φ goes
// from −aperture/2 to +aperture/2 (mean of the derivative at the midpoints
// of `elevation_samples` equal slices; equals s(+a/2) − s(−a/2) to O(h²)).
// Worked numbers for the default ARIS-like sonar (Δr = 3 mm, Δθ = 0.234°,
// aperture 14° = 0.244 rad), from Eq. 12-14:
// clang-format off
//   motion         sensitivity                    D
//   ω_x            col  ω_x cosθ / (Δθ cos²φ)     5.2 px at 5°, 10.4 px at 10°
//   t_z            row  −t_z cosφ / Δr            6.5 px at 8 cm
//   ω_y            col  ω_y sinθ / (Δθ cos²φ)     2.1 |sinθ| px at 2°: zero on
//                                                 the boresight, 0.54 px at
//                                                 the fan edge
//   t_x, t_y, ω_z  none (Eq. 11)                  0
// clang-format on
// Why the signed mean and not |∂s/∂φ| pointwise: the exact Eq. 9 keeps an
// even-in-φ dependence for t_x and t_y (the true range rate is
// −t_x cosφ cosθ, so 12 cm of t_x moves a pixel at φ = ±7° by 0.3 range bins
// less than one at φ = 0). It is the second-order term Eq. 10 drops; it
// vanishes on the φ = 0 plane and cannot tell φ from −φ, so it does not
// determine elevation, and it averages out of D exactly. It is still
// reported (`local_*`: |∂s/∂φ| × aperture at every (r, θ, φ) sample), so
// that no dependence is hidden.
//
// Verdict thresholds (on the distribution of D over the fan samples):
//   degenerate  p90(D) < 0.1 px: even the most sensitive tenth of the fan
//               moves by less than the ~0.1 px a photometric warp can
//               resolve (sub-pixel registration with bilinear interpolation
//               reaches ~0.1 px on textured images and no better on speckle);
//               the cost is flat over the whole aperture: t_x, t_y, ω_z.
//   effective   p10(D) ≥ 1 px: nine tenths of the fan move by at least one
//               resolution cell across the aperture, the paper's criterion
//               (Section III-B: a change below ρ cannot be detected, below γ
//               it needs sub-pixel optimization); an integer-pixel search
//               already separates elevations: ω_x, t_z at Table I's
//               magnitudes.
//   weak        otherwise: elevation shows only through sub-pixel changes or
//               in part of the fan. ω_y is weak at any magnitude whose
//               boresight sensitivity (∝ sinθ = 0) stays below a pixel, which
//               is the paper's "the displacement from ω_y is small".
#ifndef FLS3D_SOLVER_MOTION_OBSERVABILITY_H_
#define FLS3D_SOLVER_MOTION_OBSERVABILITY_H_

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "solver/elevation_problem.h"
#include "solver/image.h"
#include "solver/motion_field.h"
#include "solver/sonar_model.h"

namespace fls3d {

enum class MotionVerdict { kDegenerate, kWeak, kEffective };
// "degenerate", "weak", "effective".
const char* ToString(MotionVerdict verdict);
// False, naming the bad value and the valid ones, for any other name.
bool MotionVerdictFromString(const std::string& name, MotionVerdict* verdict,
                             std::string* error);

// The six components of a Twist, in this order: t_x, t_y, t_z, ω_x, ω_y, ω_z.
constexpr int kNumTwistComponents = 6;
// "tx", "ty", "tz", "wx", "wy", "wz"; "none" for any other index (e.g. -1).
const char* TwistComponentName(int component);
// The twist with only `component` (0..5) kept.
Twist TwistComponent(const Twist& twist, int component);

struct MotionObservabilityOptions {
  // The fan samples: evenly spread (stratum centres) over the range bins and
  // the beams, in pixel coordinates; `elevation_samples` slice midpoints
  // over the aperture at each. In pixels, Eq. 9's φ-sensitivity depends on
  // the range only through t_x's and t_y's even tangential terms (∝ 1/r),
  // so a few range samples suffice; the azimuth carries the structure.
  int range_samples = 16;      // >= 1
  int azimuth_samples = 64;    // >= 1
  int elevation_samples = 14;  // >= 2
  // Verdict thresholds [px], see the header comment; 0 < degenerate <
  // effective.
  double degenerate_p90_below_px = 0.1;
  double effective_p10_from_px = 1.0;

  // False, with a message naming the field, when a field is out of range.
  bool Check(std::string* error) const;
};

// Sensitivity of one motion over the fan. All *_px are displacements in
// pixels caused by an elevation change across the whole aperture.
struct SensitivitySummary {
  // D over the fan samples: median and percentiles (linear interpolation).
  double median_px = 0.0;
  double p10_px = 0.0;
  double p90_px = 0.0;
  double max_px = 0.0;
  // Medians of D's two components: range bins and beams.
  double median_range_px = 0.0;
  double median_beam_px = 0.0;
  // |∂s/∂φ| × aperture at every (r, θ, φ) sample, even-in-φ terms included.
  double local_median_px = 0.0;
  double local_p90_px = 0.0;
  double local_max_px = 0.0;
  MotionVerdict verdict = MotionVerdict::kDegenerate;
};

struct MotionObservability {
  double aperture_rad = 0.0;
  SensitivitySummary motion;  // the whole twist
  // Each twist component alone, at its magnitude in the twist.
  std::array<SensitivitySummary, kNumTwistComponents> components;
  // The non-degenerate component with the largest median D (the one that
  // carries the elevation signal); -1 when every component is degenerate.
  int dominant_component = -1;
};

// Signed ∂(row, col)/∂φ [px per rad] of the pixel at (range, azimuth) with
// elevation φ under `twist` (one frame's motion, Eq. 9).
Eigen::Vector2d ElevationSensitivityPx(const SonarModel& sonar,
                                       const Twist& twist, double range_m,
                                       double azimuth_rad,
                                       double elevation_rad);

// The signed aperture displacement (rows, cols) [px] at (range, azimuth):
// mean of ElevationSensitivityPx over `elevation_samples` slice midpoints
// of the aperture, times the aperture. D is its norm.
Eigen::Vector2d ApertureDisplacementPx(const SonarModel& sonar,
                                       const Twist& twist, double range_m,
                                       double azimuth_rad,
                                       int elevation_samples);

// The verdict for a distribution of D with these percentiles.
MotionVerdict VerdictOfDisplacement(double p10_px, double p90_px,
                                    const MotionObservabilityOptions& options);

// Summaries for the twist and each of its components, and the dominant
// component. False, with a message, when the options fail Check() or the
// twist is not finite.
bool AnalyzeMotionObservability(const SonarModel& sonar, const Twist& twist,
                                const MotionObservabilityOptions& options,
                                MotionObservability* result,
                                std::string* error);

// The analysis of each source's motion of a frame's problem (its twist is
// the first-order log of source_from_target), with default options, in
// source order; a source whose twist is not finite is left out.
std::vector<MotionObservability> AnalyzeSourceMotions(
    const ElevationProblemData& problem);

// D [px] at every pixel centre of the sonar image (rows x cols), for heat
// maps.
Image ApertureDisplacementMap(const SonarModel& sonar, const Twist& twist,
                              int elevation_samples);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_MOTION_OBSERVABILITY_H_
