// pipewalker/core/polynomial.hpp — real roots of a low-degree polynomial on an interval.
//
// Used by the exact speed limit: each envelope condition, squared, is a polynomial of degree
// <= 4 in u = v/s. Roots are isolated by the critical points (roots of the derivative, found the
// same way, down to degree 2 in closed form) and refined by bisection to full precision, so no
// root in [lo, hi] is missed, however close two roots are, short of a double root.
#pragma once

namespace pw {

// c[0] + c[1] x + ... + c[degree] x^degree, degree <= 4. Writes the distinct real roots in
// [lo, hi], ascending, into `roots` (room for `degree` values) and returns their number.
int real_roots_in(const double* c, int degree, double lo, double hi, double* roots);

double polynomial_value(const double* c, int degree, double x);

}  // namespace pw
