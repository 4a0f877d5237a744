// pipewalker/core/speed_steps.cpp — the speeds k dv as decimals (core/speed_steps.hpp).
#include "core/speed_steps.hpp"

#include <cmath>

namespace pw {
namespace {
constexpr double kExact = 9007199254740992.0;  // 2^53: every integer below is a double
}

DecimalStep decimal_step(double dv) {
  DecimalStep s;
  s.dv = dv;
  if (!(dv > 0.0) || !std::isfinite(dv)) return s;
  double scale = 1.0;  // 10^e, exact up to 10^22
  for (int e = 0; e <= 22; ++e, scale *= 10.0) {
    const double m = std::nearbyint(dv * scale);
    if (m > 0.0 && m < kExact && m / scale == dv) {
      s.m = m;
      s.scale = scale;
      return s;
    }
  }
  return s;
}

double step_multiple(const DecimalStep& s, double k) {
  const double km = k * s.m;  // exact below 2^53
  if (s.m > 0.0 && km < kExact) return km / s.scale;
  return k * s.dv;
}

double floor_to_step(double v, double dv) {
  const DecimalStep s = decimal_step(dv);
  double k = std::floor(v / dv);
  if (!(k > 0.0)) return 0.0;             // v < dv, or NaN
  if (!(k < kExact)) return k * dv;       // k dv beyond exact integers: the binary product
  // floor(v / dv) is within one of the answer (the quotient's rounding); decide on the doubles.
  for (int i = 0; i < 2 && k > 0.0 && step_multiple(s, k) > v; ++i) k -= 1.0;
  for (int i = 0; i < 2 && step_multiple(s, k + 1.0) <= v; ++i) k += 1.0;
  return k > 0.0 ? step_multiple(s, k) : 0.0;
}

}  // namespace pw
