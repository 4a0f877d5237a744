#include "core/step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/drive_limits.hpp"
#include "core/gait.hpp"
#include "core/leg_setup.hpp"
#include "core/reactions.hpp"

namespace pw {

StepSpans spans_of(StepTrajectory& st) {
  return {st.n_samples, st.t, st.q, st.qdot, st.qddot, st.torque, st.foot, st.reaction, st.supporting};
}

StepTrajectory empty_step(const Model& mo, double v) {
  StepTrajectory st;
  const std::size_t rows = std::size_t(mo.design.solver.samples) + 1;
  st.n_samples = int(rows);
  st.speed = v;
  st.period = mo.design.s / v;
  st.t.resize(rows);
  for (auto* a : {&st.q, &st.qdot, &st.qddot, &st.torque, &st.foot}) a->resize(rows * kLegs * 2);
  st.reaction.resize(rows * kLegs * 3);
  st.supporting.resize(rows * kLegs);
  return st;
}

void check_step_spans(const Model& mo, const StepSpans& out) {
  const std::size_t rows = std::size_t(mo.design.solver.samples) + 1;
  if (out.n_samples != int(rows) || out.t.size() != rows || out.q.size() != rows * kLegs * 2 ||
      out.qdot.size() != out.q.size() || out.qddot.size() != out.q.size() || out.torque.size() != out.q.size() ||
      out.foot.size() != out.q.size() || out.reaction.size() != rows * kLegs * 3 || out.supporting.size() != rows * kLegs)
    throw std::logic_error("a step's spans of another shape than the model's step");
}

StepTrajectory simulate_step(const Model& mo, double v) {
  StepTrajectory st = empty_step(mo, v);
  st.ok = simulate_step(mo, v, spans_of(st), &st.problem);
  return st;
}

namespace {

// Zeros samples [from, n) of every array but t, and t's samples [t_from, n).
void zero_from(const StepSpans& o, std::size_t t_from, std::size_t from) {
  const auto zero = [](auto span, std::size_t first) {
    std::fill(span.begin() + std::ptrdiff_t(std::min(first, span.size())), span.end(), 0);
  };
  zero(o.t, t_from);
  for (auto a : {o.q, o.qdot, o.qddot, o.torque, o.foot}) zero(a, from * kLegs * 2);
  zero(o.reaction, from * kLegs * 3);
  zero(o.supporting, from * kLegs);
}

}  // namespace

bool simulate_step(const Model& mo, double v, const StepSpans& out, std::string* problem) {
  const Design& d = mo.design;
  const int N = d.solver.samples;
  const LegLengths len = leg_lengths(mo);
  const LegInertia inertia = leg_inertia(mo);
  check_step_spans(mo, out);
  const double T = d.s / v;
  auto fail = [&](const char* why, std::size_t t_from, std::size_t from) {
    zero_from(out, t_from, from);
    if (problem) *problem = why;
    return false;
  };

  for (int n = 0; n <= N; ++n) {
    const double theta = double(n) / double(N);
    const double t = theta * T;
    out.t[n] = t;
    JointTrig trig[kPairs];
    JointRates rates[kPairs];
    FootState foot[kPairs];
    double Mx[kPairs], Mx_dd[kPairs];  // (2.5) and its d2/dt2, per pair (both legs alike, (3.2))
    double q1[kPairs], q2[kPairs];     // joint angles (1.5), per pair
    for (int k = 0; k < kPairs; ++k) {
      double tl = k >= 2 ? t + 0.5 * T : t;  // pairs (5,6), (7,8): half a period later
      while (tl >= T) tl -= T;               // periodic (3.5): t = T is t = 0
      foot[k] = foot_law_time(mo, k, tl, v);
      const auto ik = inverse_kinematics(len, foot[k].x, foot[k].y, d.gamma[k]);
      if (!ik) {
        char b[160];
        std::snprintf(b, sizeof b, "(1.6) foot of pair %d at (%.6g, %.6g) m out of reach at t/T = %.6g",
                      k + 1, foot[k].x, foot[k].y, theta);
        return fail(b, std::size_t(n) + 1, std::size_t(n));
      }
      trig[k] = *ik;
      rates[k] = joint_rates(len, trig[k], foot[k].dx, foot[k].dy, foot[k].ddx, foot[k].ddy);
      Mx[k] = leg_mass_moment(inertia, trig[k]).Mx;
      Mx_dd[k] = leg_mass_moment_x_dd(inertia, trig[k], rates[k]);
      angles_of(trig[k], q1[k], q2[k]);
    }
    const double sum_Mx = sum_over_legs(Mx[0], Mx[1], Mx[2], Mx[3]);
    const double D = sum_over_legs(Mx_dd[0], Mx_dd[1], Mx_dd[2], Mx_dd[3]);  // (4.7)
    const int plane = foot[0].supporting ? 0 : 1;
    const SupportStatics statics =
        support_statics(mo, plane, foot[front_pair(plane)].x, foot[rear_pair(plane)].x, sum_Mx);
    const auto reac = support_reactions(mo, statics, D);

    for (int i = 0; i < kLegs; ++i) {
      const int k = pair_of_leg(i);
      const TorqueTerms terms = torque_terms(inertia, trig[k], rates[k], mo.g_leg[i]);
      const auto M = drive_torques(terms, reac[i].F, reac[i].N);
      const double qv[2] = {q1[k], q2[k]}, qd[2] = {rates[k].dq1, rates[k].dq2},
                   qdd[2] = {rates[k].ddq1, rates[k].ddq2}, fp[2] = {foot[k].x, foot[k].y};
      for (int j = 0; j < 2; ++j) {
        const std::size_t idx = StepTrajectory::at(n, i, j);
        out.q[idx] = qv[j];
        out.qdot[idx] = qd[j];
        out.qddot[idx] = qdd[j];
        out.torque[idx] = M[j];
        out.foot[idx] = fp[j];
      }
      const std::size_t r = (std::size_t(n) * kLegs + i) * 3;
      out.reaction[r] = reac[i].F;
      out.reaction[r + 1] = reac[i].N;
      out.reaction[r + 2] = reac[i].Phi;
      out.supporting[std::size_t(n) * kLegs + i] = plane_of_leg(i) == plane ? 1 : 0;
    }
    // A stretched knee or a speed beyond double's range: never hand on NaN or inf as a result.
    bool finite = std::isfinite(out.t[n]);
    for (std::size_t i = std::size_t(n) * kLegs * 2; i < std::size_t(n + 1) * kLegs * 2; ++i)
      finite = finite && std::isfinite(out.q[i]) && std::isfinite(out.qdot[i]) && std::isfinite(out.qddot[i]) &&
               std::isfinite(out.torque[i]);
    for (std::size_t i = std::size_t(n) * kLegs * 3; i < std::size_t(n + 1) * kLegs * 3; ++i)
      finite = finite && std::isfinite(out.reaction[i]);
    if (!finite) {
      char b[160];
      std::snprintf(b, sizeof b, "non-finite joint rates, torques or reactions at t/T = %.6g (v = %g m/s)", theta, v);
      return fail(b, std::size_t(n) + 1, std::size_t(n) + 1);
    }
  }
  return true;
}

LimitsCheck check_limits(const Model& mo, const StepTrajectory& step, double tolerance) {
  LimitsCheck c;
  if (!step.ok) {
    c.ok = false;
    return c;
  }
  for (int n = 0; n < step.n_samples; ++n)
    for (int i = 0; i < kLegs; ++i)
      for (int j = 0; j < 2; ++j) {
        const std::size_t idx = StepTrajectory::at(n, i, j);
        const DriveLimits& dl = drive_of(mo, j);
        const EnvelopeSlack s = envelope_slack(dl, step.qdot[idx], step.torque[idx]);
        if (!(s.speed >= -tolerance * dl.max_speed && s.torque >= -tolerance * dl.stall_torque)) {
          c.ok = false;
          c.sample = n;
          c.leg = i;
          c.joint = j;
          c.condition = static_cast<int>(!(s.speed >= -tolerance * dl.max_speed) ? LimitCondition::SpeedLimit
                                                                                   : s.torque_condition);
          return c;
        }
      }
  return c;
}

}  // namespace pw
