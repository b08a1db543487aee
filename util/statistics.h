// Order statistics shared by the solver's diagnosis, the evaluation and the
// benchmarks: one definition of the median.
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

}  // namespace fls3d

#endif  // FLS3D_UTIL_STATISTICS_H_
