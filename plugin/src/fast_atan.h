// atan2 to within kFastAtan2MaxError radians, for the geometric sensor's column ranges, which
// are widened by more than that bound so that they hold every column the exact angles would
// give (the columns' own ray tests decide what is hit). Several times cheaper than std::atan2,
// which is a tenth of the sensor's time in a crowd.
//
// Internal to forager_plugin.
#ifndef FORAGER_PLUGIN_SRC_FAST_ATAN_H_
#define FORAGER_PLUGIN_SRC_FAST_ATAN_H_

#include <cmath>

namespace forager {

// The bound: six times the largest error over a dense sweep of directions (1.7e-6 rad;
// FastAtan2Test checks it).
constexpr double kFastAtan2MaxError = 1e-5;

// atan2(y, x) in [-pi, pi]; 0 for (0, 0).
inline double FastAtan2(double y, double x) {
  constexpr double kHalfPi = 1.57079632679489661923, kPi = 3.14159265358979323846;
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
  if (hi == 0) return 0;
  const double a = lo / hi;  // [0, 1]: atan(a) by an odd minimax polynomial
  const double s = a * a;
  double r =
      ((((((-0.0117212 * s + 0.05265332) * s - 0.11643287) * s + 0.19354346) * s - 0.33262347) * s +
        0.99997726) *
       a);
  if (ay > ax) r = kHalfPi - r;
  if (x < 0) r = kPi - r;
  return y < 0 ? -r : r;
}

}  // namespace forager

#endif  // FORAGER_PLUGIN_SRC_FAST_ATAN_H_
