// pipewalker/core/polynomial.hpp — real roots of a low-degree polynomial on an interval.
//
// Used by the exact speed limit: each envelope condition, squared, is a polynomial of degree
// <= 4 in u = v/s. Roots are isolated by the critical points (roots of the derivative, found the
// same way, down to degree 2 in closed form) and refined by refine_root to a few ulps, so no
// root in [lo, hi] is missed, however close two roots are, short of a double root.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace pw {

// Shrinks a bracket [lo, hi] of a sign change of f (flo = f(lo), fhi = f(hi) of opposite
// classes, a class being "f >= 0" or "f < 0") to a width of at most 4 ulps (often neighbouring
// doubles), and returns the end on lo's side. Illinois false position, with a bisection whenever a step fails to halve the
// bracket, so it converges superlinearly on smooth f and never slower than bisection.
template <class F>
double refine_root(F&& f, double lo, double hi, double flo, double fhi) {
  const bool lo_class = flo >= 0.0;
  int last = 0;  // which end moved last: -1 lo, +1 hi
  double width = hi - lo;
  for (int it = 0; it < 200; ++it) {
    double m = lo + (hi - lo) * (flo / (flo - fhi));
    const bool slow = (hi - lo) > 0.5 * width;
    if (it % 2 == 1) width = hi - lo;
    if (!(m > lo && m < hi) || (it % 2 == 1 && slow)) m = 0.5 * (lo + hi);
    if (!(m > lo && m < hi)) break;
    if (hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(lo), std::abs(hi))) break;
    const double fm = f(m);
    if ((fm >= 0.0) == lo_class) {
      lo = m;
      flo = fm;
      if (last == -1) fhi *= 0.5;
      last = -1;
    } else {
      hi = m;
      fhi = fm;
      if (last == 1) flo *= 0.5;
      last = 1;
    }
  }
  return lo;
}

// c[0] + c[1] x + ... + c[degree] x^degree, degree <= 4. Writes the distinct real roots in
// [lo, hi], ascending, into `roots` (room for `degree` values) and returns their number.
int real_roots_in(const double* c, int degree, double lo, double hi, double* roots);

double polynomial_value(const double* c, int degree, double x);

}  // namespace pw
