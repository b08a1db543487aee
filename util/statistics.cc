#include "util/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fls3d {

double Median(std::vector<double>* values) {
  const size_t n = values->size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const auto middle = values->begin() + n / 2;
  std::nth_element(values->begin(), middle, values->end());
  if (n % 2 == 1) return *middle;
  // The lower middle is the largest value before `middle`.
  const double lower = *std::max_element(values->begin(), middle);
  return 0.5 * (lower + *middle);
}

double MedianWithoutNaN(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(),
                              [](double v) { return std::isnan(v); }),
               values.end());
  return Median(&values);
}

}  // namespace fls3d
