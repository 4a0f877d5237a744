#include "core/polynomial.hpp"

#include <algorithm>
#include <cmath>

namespace pw {

double polynomial_value(const double* c, int n, double x) {
  double v = c[n];
  for (int k = n - 1; k >= 0; --k) v = v * x + c[k];
  return v;
}

namespace {

// A sign change of p on [a, b], refined to the last bit.
double bisect(const double* c, int n, double a, double b, double fa) {
  auto p = [&](double x) { return polynomial_value(c, n, x); };
  return refine_root(p, a, b, fa, p(b));
}

}  // namespace

int real_roots_in(const double* c_in, int n, double lo, double hi, double* roots) {
  // Trim leading coefficients negligible against the others on this interval.
  double c[5];
  for (int k = 0; k <= n; ++k) c[k] = c_in[k];
  const double xmax = std::max(std::abs(lo), std::abs(hi));
  auto magnitude = [&](int k) { return std::abs(c[k]) * std::pow(std::max(xmax, 1e-300), k); };
  double big = 0.0;
  for (int k = 0; k <= n; ++k) big = std::max(big, magnitude(k));
  if (big == 0.0) return 0;
  while (n > 0 && magnitude(n) <= 1e-15 * big) --n;
  if (n == 0) return 0;
  if (lo > hi) return 0;

  // Critical points split [lo, hi] into monotone pieces.
  double pts[6];
  int np = 0;
  pts[np++] = lo;
  if (n >= 2) {
    double dc[4];
    for (int k = 1; k <= n; ++k) dc[k - 1] = k * c[k];
    double crit[4];
    int nc = 0;
    if (n == 2) {
      const double x = -dc[0] / dc[1];
      if (x > lo && x < hi) crit[nc++] = x;
    } else {
      nc = real_roots_in(dc, n - 1, lo, hi, crit);
    }
    for (int k = 0; k < nc; ++k)
      if (crit[k] > pts[np - 1] && crit[k] < hi) pts[np++] = crit[k];
  }
  pts[np++] = hi;

  int nr = 0;
  double fa = polynomial_value(c, n, pts[0]);
  if (fa == 0.0) roots[nr++] = pts[0];
  for (int k = 1; k < np; ++k) {
    const double a = pts[k - 1], b = pts[k];
    const double fb = polynomial_value(c, n, b);
    if (fb == 0.0) {
      if (nr == 0 || roots[nr - 1] != b) roots[nr++] = b;
    } else if (fa != 0.0 && (fa < 0.0) != (fb < 0.0)) {
      roots[nr++] = bisect(c, n, a, b, fa);
    }
    fa = fb;
    if (nr >= n) break;
  }
  return nr;
}

}  // namespace pw
