// The geometric sensor's search for a geom's rows in one image column (internal to the plugin;
// tests/plugin/geometric_sensor_test.cc checks it against the standard library's).
#ifndef FORAGER_PLUGIN_SRC_ROW_SEARCH_H_
#define FORAGER_PLUGIN_SRC_ROW_SEARCH_H_

#include <cmath>

namespace forager {

// In a column's groups of rows (the rows that sample one face pixel share its tan(elevation)),
// `tan` holding one value per group, decreasing down the column (n >= 1 groups): the first
// group whose value is at most v (kAt: std::lower_bound with std::greater) or below v
// (std::upper_bound with std::greater); n if none. The values lie nearly evenly spaced (a
// face's pixel rows do), so the group is guessed from the first value and the inverse of the
// spacing `inv_step`, then stepped to; the answer does not depend on the guess.
template <bool kAt>
inline int FirstGroupBy(const double* tan, int n, double inv_step, double v) {
  const auto past = [v](double t) { return kAt ? t > v : t >= v; };
  const double guess = std::ceil((tan[0] - v) * inv_step);
  int j = guess > 0 ? (guess < n ? static_cast<int>(guess) : n) : 0;  // NaN: 0
  while (j > 0 && !past(tan[j - 1])) --j;
  while (j < n && past(tan[j])) ++j;
  return j;
}

}  // namespace forager

#endif  // FORAGER_PLUGIN_SRC_ROW_SEARCH_H_
