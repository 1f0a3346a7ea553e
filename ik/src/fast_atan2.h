// atan2 by a polynomial (Abramowitz & Stegun 4.4.49, |error| ≤ 2e-8 rad): the swivel search
// evaluates three Euler angles for ~100 candidates per arm, where libm's atan2 would dominate.
// Branch-free (selects only), so the candidate loops vectorise and never mispredict.
#pragma once

#include <cmath>

namespace reachlab::ik::detail {

inline double fastAtan2(double y, double x) {
  constexpr double kPi = 3.14159265358979323846;
  const double ax = std::fabs(x), ay = std::fabs(y);
  const bool steep = ay > ax;
  const double big = steep ? ay : ax;
  const double small = steep ? ax : ay;
  const double t = small / (big > 1e-300 ? big : 1e-300);  // in [0, 1]; 0 when x = y = 0
  const double t2 = t * t;
  double p = 0.0028662257;
  p = p * t2 - 0.0161657367;
  p = p * t2 + 0.0429096138;
  p = p * t2 - 0.0752896400;
  p = p * t2 + 0.1065626393;
  p = p * t2 - 0.1420889944;
  p = p * t2 + 0.1999355085;
  p = p * t2 - 0.3333314528;
  double r = t + t * t2 * p;
  r = steep ? 0.5 * kPi - r : r;
  r = x < 0.0 ? kPi - r : r;
  return y < 0.0 ? -r : r;
}

}  // namespace reachlab::ik::detail
