#include "core/parameters.hpp"

#include <array>
#include <cmath>
#include <string>

namespace pw {
namespace {

// Accessors as captureless lambdas converted to function pointers.
#define PW_SCALAR(KEY, UNIT, DESC, RULE, FIELD)                                            \
  ParameterSpec {                                                                          \
    KEY, UNIT, DESC, ValueRule::RULE, [](const Design& d) { return d.FIELD; },             \
        [](Design& d, double v) { d.FIELD = v; }                                           \
  }
// Optional-valued (derived by default): reading an unset one gives NaN; make_model resolves it.
#define PW_OPTIONAL(KEY, UNIT, DESC, RULE, FIELD)                                          \
  ParameterSpec {                                                                          \
    KEY, UNIT, DESC, ValueRule::RULE,                                                      \
        [](const Design& d) { return d.FIELD ? *d.FIELD : std::nan(""); },                  \
        [](Design& d, double v) { d.FIELD = v; }                                           \
  }
#define PW_PAIR(KEY, UNIT, DESC, RULE, FIELD, K)                                           \
  ParameterSpec {                                                                          \
    KEY, UNIT, DESC, ValueRule::RULE, [](const Design& d) { return double(d.FIELD[K]); },  \
        [](Design& d, double v) { d.FIELD[K] = static_cast<decltype(d.FIELD)::value_type>(v); } \
  }
#define PW_ALL_PAIRS(KEY, UNIT, DESC, RULE, FIELD)                                         \
  ParameterSpec {                                                                          \
    KEY, UNIT, DESC, ValueRule::RULE, [](const Design& d) { return double(d.FIELD[0]); },  \
        [](Design& d, double v) {                                                          \
          for (auto& e : d.FIELD) e = static_cast<std::decay_t<decltype(e)>>(v);           \
        }                                                                                  \
  }
#define PW_DRIVE(JOINT, NAME, UNIT, DESC, FIELD) \
  PW_SCALAR("drives." #JOINT "." NAME, UNIT, DESC, Positive, JOINT.FIELD)

const std::array kTable = {
    PW_SCALAR("robot.a", "m", "x of the front hips A1, A2, A5, A6 (1.2)", Finite, a),
    PW_SCALAR("robot.b", "m", "x of the rear hips A3, A4, A7, A8 (1.2)", Finite, b),
    PW_SCALAR("robot.d", "m", "distance of the hips from the robot axis (1.2)", Positive, d),
    PW_SCALAR("robot.l1", "m", "length of link 1 (hip to knee)", Positive, l1),
    PW_SCALAR("robot.l2", "m", "length of link 2 (knee to foot)", Positive, l2),
    PW_SCALAR("robot.a1", "m", "centre of mass of link 1, along the link", Finite, a1),
    PW_SCALAR("robot.b1", "m", "centre of mass of link 1, across the link", Finite, b1),
    PW_OPTIONAL("robot.a2", "m", "centre of mass of link 2 from the knee, along (default l2/2)", Finite, a2),
    PW_OPTIONAL("robot.b2", "m", "centre of mass of link 2, across (default 0)", Finite, b2),
    PW_SCALAR("mass.m", "kg", "body mass", Positive, m),
    PW_SCALAR("mass.m1", "kg", "mass of link 1", Positive, m1),
    PW_SCALAR("mass.m2", "kg", "mass of link 2", Positive, m2),
    PW_SCALAR("mass.I1", "kg m^2", "moment of inertia of link 1 about the hip axis", Positive, I1),
    PW_OPTIONAL("mass.I2", "kg m^2", "moment of inertia of link 2 about the knee axis (default m2 l2^2/3)", Positive, I2),
    PW_SCALAR("pipe.radius", "m", "pipe radius rho", Positive, pipe_radius),
    PW_SCALAR("pipe.inclination", "rad", "inclination delta of the pipe axis to the horizontal", Finite, inclination),
    PW_SCALAR("pipe.roll", "rad", "roll alpha of the body about its axis", Finite, roll),
    PW_SCALAR("gait.s", "m", "step length s = v T", Positive, s),
    PW_ALL_PAIRS("gait.x2", "m", "touchdown foot position x2, all pairs", Finite, x2),
    PW_PAIR("gait.x2[0]", "m", "touchdown foot position x2 of legs (1,2)", Finite, x2, 0),
    PW_PAIR("gait.x2[1]", "m", "touchdown foot position x2 of legs (3,4)", Finite, x2, 1),
    PW_PAIR("gait.x2[2]", "m", "touchdown foot position x2 of legs (5,6)", Finite, x2, 2),
    PW_PAIR("gait.x2[3]", "m", "touchdown foot position x2 of legs (7,8)", Finite, x2, 3),
    PW_ALL_PAIRS("gait.gamma", "1", "knee branch gamma of (1.5), all pairs", Sign, gamma),
    PW_PAIR("gait.gamma[0]", "1", "knee branch gamma of legs (1,2)", Sign, gamma, 0),
    PW_PAIR("gait.gamma[1]", "1", "knee branch gamma of legs (3,4)", Sign, gamma, 1),
    PW_PAIR("gait.gamma[2]", "1", "knee branch gamma of legs (5,6)", Sign, gamma, 2),
    PW_PAIR("gait.gamma[3]", "1", "knee branch gamma of legs (7,8)", Sign, gamma, 3),
    ParameterSpec{"gait.lift", "m", "swing height Delta (3.11) (default 0.5 min(h - l1, h - l2))",
                  ValueRule::Positive,
                  [](const Design& d) { return d.lift_rule == LiftRule::Fixed ? d.lift_value : std::nan(""); },
                  [](Design& d, double v) {
                    d.lift_rule = LiftRule::Fixed;
                    d.lift_value = v;
                  }},
    PW_SCALAR("gait.tau_ratio", "1", "safety interval tau1 = tau / T", OpenUnitQuarter, tau_ratio),
    PW_SCALAR("env.g", "m/s^2", "gravitational acceleration", Positive, g),
    PW_SCALAR("env.mu", "1", "friction coefficient between foot and wall", Positive, mu),
    PW_DRIVE(hip, "max_speed", "rad/s", "hip no-load speed w0 (5.5)", max_speed),
    PW_DRIVE(hip, "current_torque", "N m", "hip current limit Mc (5.6)", current_torque),
    PW_DRIVE(hip, "braking_torque", "N m", "hip braking limit Mb (5.6)", braking_torque),
    PW_DRIVE(hip, "stall_torque", "N m", "hip DC motor line M0 (5.6)", stall_torque),
    PW_DRIVE(knee, "max_speed", "rad/s", "knee no-load speed w0 (5.5)", max_speed),
    PW_DRIVE(knee, "current_torque", "N m", "knee current limit Mc (5.6)", current_torque),
    PW_DRIVE(knee, "braking_torque", "N m", "knee braking limit Mb (5.6)", braking_torque),
    PW_DRIVE(knee, "stall_torque", "N m", "knee DC motor line M0 (5.6)", stall_torque),
    PW_SCALAR("solver.dv", "m/s", "velocity step of the scan; exact mode rounds down to it", Positive, solver.dv),
    ParameterSpec{"solver.samples", "1", "samples per step, t = n T / samples", ValueRule::PositiveInteger,
                  [](const Design& d) { return double(d.solver.samples); },
                  [](Design& d, double v) { d.solver.samples = static_cast<int>(v); }},
    PW_SCALAR("solver.v_max", "m/s", "speed cap: reported when no limit binds below it", Positive, solver.v_max),
};

#undef PW_SCALAR
#undef PW_OPTIONAL
#undef PW_PAIR
#undef PW_ALL_PAIRS
#undef PW_DRIVE

}  // namespace

std::span<const ParameterSpec> parameter_table() { return kTable; }

const ParameterSpec* find_parameter(std::string_view key) {
  for (const auto& p : kTable)
    if (p.key == key) return &p;
  return nullptr;
}

std::optional<std::string> check_value(const ParameterSpec& spec, double v) {
  if (!std::isfinite(v)) return "must be a finite number";
  // Products of two such values (squared in the exact solver's quartics) must stay finite.
  if (std::abs(v) > kMaxParameterMagnitude) return "must be at most 1e100 in magnitude (larger values overflow the solver's products)";
  switch (spec.rule) {
    case ValueRule::Finite: return std::nullopt;
    case ValueRule::Positive:
      if (v <= 0.0) return "must be > 0";
      return std::nullopt;
    case ValueRule::NonNegative:
      if (v < 0.0) return "must be >= 0";
      return std::nullopt;
    case ValueRule::Sign:
      if (v != 1.0 && v != -1.0) return "must be +1 or -1";
      return std::nullopt;
    case ValueRule::PositiveInteger:
      if (v < 1.0 || v != std::floor(v) || v > 1e7) return "must be a whole number in [1, 10^7]";
      return std::nullopt;
    case ValueRule::OpenUnitQuarter:
      if (v < 0.0 || v >= 0.25) return "must be in [0, 0.25)";
      return std::nullopt;
  }
  return std::nullopt;
}

std::string_view describe_rule(ValueRule rule) {
  switch (rule) {
    case ValueRule::Finite: return "a finite number";
    case ValueRule::Positive: return "a positive number";
    case ValueRule::NonNegative: return "a non-negative number";
    case ValueRule::Sign: return "+1 or -1";
    case ValueRule::PositiveInteger: return "a whole number in [1, 10^7]";
    case ValueRule::OpenUnitQuarter: return "a number in [0, 0.25)";
  }
  return "a number";
}

}  // namespace pw
