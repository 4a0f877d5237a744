// pipewalker/core/design.hpp — the design description (groups A-F of section 5 of the paper).
//
// ============================================================================================
//  UNITS: everything inside pipewalker is SI. Lengths in metres, masses in kilograms, moments
//  of inertia in kg m^2, angles in radians, angular speeds in rad/s, torques in N m, speeds in
//  m/s, time in seconds. Job files use the same units; nothing is converted anywhere.
// ============================================================================================
//
// `Design` is the plain, user-facing description: every value a job file can set. Values the
// paper derives from others (a2, b2, I2, the swing height) are optional; unset, they follow the
// paper's assumptions for the current l2 and clearance. `Model` (model.hpp) resolves them.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "core/words.hpp"

namespace pw {

// Drive envelope of one joint, (5.5)-(5.6) and Fig. 4 of the paper.
struct DriveLimits {
  double max_speed;       // w0  [rad/s]  no-load speed of the DC motor line, also |q'| limit (5.5)
  double current_torque;  // M_* [N m]    current (armature) limit for 0 <= q' <= w*
  double braking_torque;  // M^* [N m]    limit while braking (torque against the motion)
  double stall_torque;    // M0  [N m]    DC motor line M0 (1 - q'/w0)
};

// How kappa1 of (4.10) is chosen.
enum class KappaRule {
  Quarter,  // kappa1 = 1/4: the along-pipe load shared equally by both pairs (the paper's tables)
  MinMax,   // kappa1 in [0, 1/2] minimising max(N1..N4), the paper's alternative (section 4)
};

// How V is found.
enum class SpeedMode {
  Exact,  // one kinematic pass and the scaling law; V = floor(V_exact/dv) dv
          // (docs/MODEL.md#exact-v-the-scaling-law)
  Scan,   // the paper's method: re-simulate at v = dv, 2dv, ... until a limit breaks
};

// How the swing height Delta (3.11) is chosen when the job does not give a number.
enum class LiftRule {
  HalfMinClearance,  // Delta = 0.5 min(h - l1, h - l2)  (satisfies (3.17), docs/MODEL.md#swing-height)
  HalfMaxClearance,  // Delta = 0.5 max(h - l1, h - l2)  (as printed in the paper)
  Fixed,             // Delta = Design::lift_value
};

// The words of these enums in job files, outputs and messages (core/words.hpp).
PW_ENUM_WORDS(KappaRule, "quarter", "minmax");
PW_ENUM_WORDS(SpeedMode, "exact", "scan");
PW_ENUM_WORDS(LiftRule, "min", "max", "fixed");  // a job writes a number for "fixed"

struct SolverSettings {
  double dv = 0.001;        // [m/s] velocity step of the scan; exact mode rounds V_exact down to it
  int samples = 100;        // samples per step: t = n T / samples, n = 0..samples
  KappaRule kappa = KappaRule::Quarter;
  SpeedMode mode = SpeedMode::Exact;
  double v_max = 10.0;      // [m/s] cap: a design whose limits never bind below it reports the cap
};

// Number of leg pairs (1,2), (3,4), (5,6), (7,8), and legs.
inline constexpr int kPairs = 4;
inline constexpr int kLegs = 8;
// Slots for the job's own variables ([define], core/user_keys.hpp).
inline constexpr std::size_t kUserKeys = 32;

struct Design {
  // A. Robot geometry [m], section 1: hips A1..A8 at x = a (front) and b (rear), distance d from
  // the axis; link lengths l1 (hip-knee), l2 (knee-foot); link centres of mass (a1, b1) in the
  // frame of link 1, (a2, b2) in the frame of link 2 (from the knee).
  double a = 0.4, b = -0.4, d = 0.1125;
  double l1 = 0.15, l2 = 0.15;
  double a1 = 0.075, b1 = 0.0;
  std::optional<double> a2, b2;  // default: link 2 a uniform rod, a2 = l2/2, b2 = 0

  // B. Pipe: radius rho [m], inclination delta of its axis to the horizontal [rad], roll alpha of
  // the body about its axis [rad].
  double pipe_radius = 0.375;
  double inclination = 0.0;
  double roll = 0.0;

  // C. Inertia: body mass m, link masses m1, m2 [kg]; I1, I2 about the hip and knee axes [kg m^2].
  double m = 5.0, m1 = 1.0, m2 = 1.0;
  double I1 = 0.008;
  std::optional<double> I2;  // default: uniform rod about its end, m2 l2^2 / 3

  // D. Gait (section 3): step length s [m]; touchdown foot position x2 [m] and knee branch gamma
  // (+1 or -1) per pair (1,2), (3,4), (5,6), (7,8); swing height Delta; tau1 = tau / T.
  double s = 0.30;
  std::array<double, kPairs> x2{0.08, 0.08, 0.08, 0.08};
  std::array<int, kPairs> gamma{1, 1, 1, 1};
  LiftRule lift_rule = LiftRule::HalfMinClearance;
  double lift_value = 0.0;  // [m], used when lift_rule == Fixed
  double tau_ratio = 0.025;

  // E. Environment: gravity g [m/s^2], friction coefficient mu between foot and wall.
  double g = 9.81;
  double mu = 1.0;

  // Drive limits per joint (section 5; knee speed limit corrected, docs/MODEL.md#knee-speed-limit).
  DriveLimits hip{1.363, 43.0, 68.0, 276.0};
  DriveLimits knee{2.726, 22.0, 35.0, 138.0};

  // F. Solver settings.
  SolverSettings solver;

  // The values of the job's [define] variables (define.NAME, core/user_keys.hpp), by slot: never
  // read by the physics, carried so that derived keys can follow them design by design.
  std::array<double, kUserKeys> user{};
};

// The paper's Example 1 design with the corrections of
// docs/MODEL.md#corrections-to-the-printed-paper: the defaults above.
inline Design paper_design() { return Design{}; }

}  // namespace pw
