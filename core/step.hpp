// pipewalker/core/step.hpp — one step of the gait at a given speed, in the time domain.
//
// Samples t_n = n T / samples, n = 0..samples, T = s / v. At each sample: the foot law (3.10),
// (3.11) in time, joint angles by (1.5), rates through the Jacobian, the support reactions
// (4.9)-(4.22) and the drive torques (2.16). This is the paper's simulation; scan mode calls it
// once per trial speed, and it is the independent reference for the exact mode's coefficients.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/model.hpp"

namespace pw {

class SpeedWorkspace;  // core/speed_limit.hpp

// Shapes are given as [dims]; storage is row-major, contiguous.
struct StepTrajectory {
  int n_samples = 0;         // samples + 1 rows
  double speed = 0.0;        // v [m/s]
  double period = 0.0;       // T = s / v [s]
  std::vector<double> t;         // [n]          time [s]
  std::vector<double> q;         // [n][8][2]    joint angles (hip q1, knee q2) [rad]
  std::vector<double> qdot;      // [n][8][2]    [rad/s]
  std::vector<double> qddot;     // [n][8][2]    [rad/s^2]
  std::vector<double> torque;    // [n][8][2]    drive torques M1, M2 [N m]
  std::vector<double> foot;      // [n][8][2]    foot (x_i, y_i) in the leg frame [m]
  std::vector<double> reaction;  // [n][8][3]    wall force (F, N, Phi) in the leg frame [N]
  std::vector<unsigned char> supporting;  // [n][8]  1 while the leg carries load

  bool ok = true;       // false if a foot left the reach (1.6) or a knee stretched
  std::string problem;  // why not ok

  static std::size_t at(int n, int leg, int joint) { return (std::size_t(n) * kLegs + leg) * 2 + joint; }
};

// One step's arrays in storage another owns (a row of a sweep's stacked steps): the shapes of
// StepTrajectory's arrays, each span exactly that long for `n_samples` rows.
struct StepSpans {
  int n_samples = 0;
  std::span<double> t, q, qdot, qddot, torque, foot, reaction;
  std::span<unsigned char> supporting;
};
// The spans of `step`'s own arrays.
StepSpans spans_of(StepTrajectory& step);

// A step's arrays for `model` (samples + 1 rows, values zero) at speed v.
StepTrajectory empty_step(const Model& model, double v);
// Throws std::logic_error unless `out` has the shapes of `model`'s step.
void check_step_spans(const Model& model, const StepSpans& out);

// Simulates one step at speed v > 0 in the time domain, sample by sample: the paper's simulation
// and the independent reference. Gait feasibility is not checked here (see check_gait).
StepTrajectory simulate_step(const Model& model, double v);
// The same into `out` (n_samples = samples + 1), every value written whatever was there: a step
// that breaks off (see StepTrajectory::ok) keeps the samples computed and zeros after them.
// Returns false if it broke off, with the reason in `problem` (if given).
bool simulate_step(const Model& model, double v, const StepSpans& out, std::string* problem = nullptr);

// The same step from the exact speed limit's tables in `ws` (the kinematic pass in the phase
// theta = t/T, scaled to v: core/scaled_step.cpp), 3 to 4 times faster: equal to simulate_step
// to rounding, with the torques the speed limit decides V on. What sweeps store, `simulate` writes
// and `optimize` reports. A step that breaks off is simulate_step's, with its reason.
bool scaled_step(const Model& model, double v, const StepSpans& out, SpeedWorkspace& ws, std::string* problem = nullptr);
StepTrajectory scaled_step(const Model& model, double v, SpeedWorkspace& ws);

// Whether every joint at every sample of `step` meets (5.5)-(5.6); if not, the first violation.
// `tolerance` (relative, >= 0): a slack down to -tolerance times the limit's scale (w0 for the
// speed, M0 for the torque) still counts as met. 0: exact. At exactly V_exact the binding limit
// holds with equality, and legs that read the same law half a period later (pairs 5-8) compute
// it in another order: a tolerance of kRoundingTolerance tells that rounding from a break.
struct LimitsCheck {
  bool ok = true;
  int sample = -1, leg = -1, joint = -1;
  int condition = 0;  // LimitCondition
};
inline constexpr double kRoundingTolerance = 1e-12;
LimitsCheck check_limits(const Model& model, const StepTrajectory& step, double tolerance = 0.0);

}  // namespace pw
