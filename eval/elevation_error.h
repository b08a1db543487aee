// The elevation-map error against ground truth: the paper's MAE (Eq. 18),
//   MAE = β / N Σ_p |φ̂(p) - φ(p)|,
// reported in radians (β = 1 only: the paper's β = 1000 rescales to
// milliradians) over the N pixels where both maps are finite. Pixels with
// ground truth but no estimate do not enter the mean; they are counted, so
// that a sparse estimate shows as low coverage rather than a low error.
#ifndef FLS3D_EVAL_ELEVATION_ERROR_H_
#define FLS3D_EVAL_ELEVATION_ERROR_H_

#include <limits>
#include <vector>

#include "solver/image.h"

namespace fls3d {

struct ElevationErrorStats {
  int num_pixels = 0;        // pixels with a finite estimate and truth
  int num_truth_pixels = 0;  // pixels with a finite truth
  // Undefined (NaN; null in JSON) when num_pixels = 0: no error is not a
  // zero error (issue 21, case 10).
  double mae_rad = std::numeric_limits<double>::quiet_NaN();  // Eq. 18, β = 1
  double median_abs_error_rad = std::numeric_limits<double>::quiet_NaN();
  // num_pixels / num_truth_pixels, in [0, 1]; 0 without truth.
  double coverage() const {
    return num_truth_pixels > 0 ? double(num_pixels) / num_truth_pixels : 0.0;
  }
};

// Maps of different sizes compare no pixel (all counts 0).
ElevationErrorStats CompareElevation(const Image& estimate, const Image& truth);

}  // namespace fls3d

#endif  // FLS3D_EVAL_ELEVATION_ERROR_H_
