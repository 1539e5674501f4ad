// The geometric sensor's search for a geom's rows in one image column (internal to the plugin;
// tests/plugin/geometric_sensor_test.cc checks it against the standard library's).
#ifndef FORAGER_PLUGIN_SRC_ROW_SEARCH_H_
#define FORAGER_PLUGIN_SRC_ROW_SEARCH_H_

namespace forager {

// In a column's tan(elevation), non-increasing down the rows (n >= 1): the first row whose
// value is at most v (kAt: std::lower_bound with std::greater) or below v (std::upper_bound
// with std::greater); n if none. Without branches on the data, which the sensor's column loop
// cannot predict.
template <bool kAt>
inline int FirstRowBy(const double* te, int n, double v) {
  const auto past = [v](double t) { return kAt ? t > v : t >= v; };
  const double* base = te;
  for (int len = n; len > 1;) {
    const int half = len / 2;
    base = past(base[half]) ? base + half : base;
    len -= half;
  }
  return static_cast<int>(base - te) + past(*base);
}

inline int FirstRowAtOrBelow(const double* te, int n, double v) {
  return FirstRowBy<true>(te, n, v);
}
inline int FirstRowBelow(const double* te, int n, double v) {
  return FirstRowBy<false>(te, n, v);
}

}  // namespace forager

#endif  // FORAGER_PLUGIN_SRC_ROW_SEARCH_H_
