// Order statistics shared by the solver's diagnosis, the evaluation and the
// benchmarks: one definition of the median, and of the robust scales built
// on the median absolute deviation (MAD).
#ifndef FLS3D_UTIL_STATISTICS_H_
#define FLS3D_UTIL_STATISTICS_H_

#include <vector>

namespace fls3d {

// The median of `values` (the mean of the two middle ones for an even
// count); NaN when empty. Reorders `values`.
double Median(std::vector<double>* values);

// The median of the values that are not NaN (infinities count, so a set
// with more than half infinite has an infinite median); NaN when none.
double MedianWithoutNaN(std::vector<double> values);

// σ of a Gaussian per MAD: σ = 1.4826 × median |e − median e|.
constexpr double kMadToSigma = 1.4826;

// The element of rank n / 2 (the upper middle for an even count, no
// averaging: the robust scales below take it); 0 when empty. Reorders.
double UpperMedian(std::vector<double>* values);

// kMadToSigma × the upper median of |e|: the σ of residuals centred on 0
// by construction (a fit's). 0 when empty.
double ZeroCentredScale(std::vector<double> residuals);

// kMadToSigma × the upper median of |e − upper median e|: the σ of values
// whose centre is not known. 0 when empty.
double MadScale(std::vector<double> values);

}  // namespace fls3d

#endif  // FLS3D_UTIL_STATISTICS_H_
