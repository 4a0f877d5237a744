// pipewalker/core/speed_steps.hpp — the speeds k dv (V, the scan's v_k) as decimals.
//
// V is the largest multiple of the velocity step dv (solver.dv, a decimal in the job file such as
// 0.001) not above V_exact, and the paper's scan tries v_k = k dv. Computed in binary, k * dv is
// not the double of the decimal k dv (51 * 0.001 = 0.051000000000000004, not 0.051): here dv is
// read back as the decimal m / 10^e with the fewest decimals e that gives dv, and k dv is the
// double nearest (k m) / 10^e, a correctly rounded quotient of two exact doubles. A dv with no
// such form (more than 22 decimals, or m beyond 2^53) keeps the binary product.
#pragma once

namespace pw {

struct DecimalStep {
  double m = 0.0;      // dv = m / scale; 0: no decimal form found
  double scale = 1.0;  // 10^e
  double dv = 0.0;     // the step itself
};
DecimalStep decimal_step(double dv);

// k dv [m/s] for an integer k >= 0 (as a double).
double step_multiple(const DecimalStep& step, double k);

// The largest k dv (as step_multiple gives it) not above v, or 0 when none is (v < dv, NaN).
double floor_to_step(double v, double dv);

}  // namespace pw
