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

double UpperMedian(std::vector<double>* values) {
  if (values->empty()) return 0.0;
  const auto middle = values->begin() + values->size() / 2;
  std::nth_element(values->begin(), middle, values->end());
  return *middle;
}

double ZeroCentredScale(std::vector<double> residuals) {
  for (double& e : residuals) e = std::abs(e);
  return kMadToSigma * UpperMedian(&residuals);
}

double MadScale(std::vector<double> values) {
  const double centre = UpperMedian(&values);
  for (double& e : values) e = std::abs(e - centre);
  return kMadToSigma * UpperMedian(&values);
}

double MedianWithoutNaN(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(),
                              [](double v) { return std::isnan(v); }),
               values.end());
  return Median(&values);
}

}  // namespace fls3d
