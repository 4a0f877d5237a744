// pipewalker/core/design_keys.hpp — the design's numeric parameters as job keys: one row each,
// written once here and expanded into core/parameters.cpp's table (which the job parser, sweeps,
// optimisation variables, `pipewalker keys`, the fingerprint and the docs all read).
//
//     X(KEY, FIELD, UNIT, RULE, TEXT)
//   KEY    job-file key; "gait.x2" names all four pairs, "gait.x2[k]" pair k
//   FIELD  the member of pw::Design (core/design.hpp) it reads and sets; its initialiser is the
//          default (an unset std::optional: derived from others, see TEXT)
//   UNIT   SI unit, "1" dimensionless
//   RULE   a pw::ValueRule (core/parameters.hpp)
//   TEXT   one line, with the paper's symbol and equation
// A std::array field names all its elements at once (the row sets every one); a std::optional
// field reads NaN while unset. gait.lift, a number or a rule word, has its own row in
// core/parameters.cpp (setting it fixes the swing height).
#pragma once

// clang-format off
#define PW_DESIGN_PARAMETERS(X)                                                                                   \
  X("robot.a", a, "m", Finite, "x of the front hips A1, A2, A5, A6 (1.2)")                                        \
  X("robot.b", b, "m", Finite, "x of the rear hips A3, A4, A7, A8 (1.2)")                                         \
  X("robot.d", d, "m", Positive, "distance of the hips from the robot axis (1.2)")                                \
  X("robot.l1", l1, "m", Positive, "length of link 1 (hip to knee)")                                              \
  X("robot.l2", l2, "m", Positive, "length of link 2 (knee to foot)")                                             \
  X("robot.a1", a1, "m", Finite, "centre of mass of link 1, along the link")                                      \
  X("robot.b1", b1, "m", Finite, "centre of mass of link 1, across the link")                                     \
  X("robot.a2", a2, "m", Finite, "centre of mass of link 2 from the knee, along (default l2/2)")                  \
  X("robot.b2", b2, "m", Finite, "centre of mass of link 2, across (default 0)")                                  \
  X("mass.m", m, "kg", Positive, "body mass")                                                                      \
  X("mass.m1", m1, "kg", Positive, "mass of link 1")                                                               \
  X("mass.m2", m2, "kg", Positive, "mass of link 2")                                                               \
  X("mass.I1", I1, "kg m^2", Positive, "moment of inertia of link 1 about the hip axis")                          \
  X("mass.I2", I2, "kg m^2", Positive, "moment of inertia of link 2 about the knee axis (default m2 l2^2/3)")     \
  X("pipe.radius", pipe_radius, "m", Positive, "pipe radius rho")                                                  \
  X("pipe.inclination", inclination, "rad", Finite, "inclination delta of the pipe axis to the horizontal")       \
  X("pipe.roll", roll, "rad", Finite, "roll alpha of the body about its axis")                                     \
  X("gait.s", s, "m", Positive, "step length s = v T")                                                             \
  X("gait.x2", x2, "m", Finite, "touchdown foot position x2, all pairs")                                           \
  X("gait.x2[0]", x2[0], "m", Finite, "touchdown foot position x2 of legs (1,2)")                                  \
  X("gait.x2[1]", x2[1], "m", Finite, "touchdown foot position x2 of legs (3,4)")                                  \
  X("gait.x2[2]", x2[2], "m", Finite, "touchdown foot position x2 of legs (5,6)")                                  \
  X("gait.x2[3]", x2[3], "m", Finite, "touchdown foot position x2 of legs (7,8)")                                  \
  X("gait.gamma", gamma, "1", Sign, "knee branch gamma of (1.5), all pairs")                                      \
  X("gait.gamma[0]", gamma[0], "1", Sign, "knee branch gamma of legs (1,2)")                                       \
  X("gait.gamma[1]", gamma[1], "1", Sign, "knee branch gamma of legs (3,4)")                                       \
  X("gait.gamma[2]", gamma[2], "1", Sign, "knee branch gamma of legs (5,6)")                                       \
  X("gait.gamma[3]", gamma[3], "1", Sign, "knee branch gamma of legs (7,8)")                                       \
  X("gait.tau_ratio", tau_ratio, "1", OpenUnitQuarter, "safety interval tau1 = tau / T")                          \
  X("env.g", g, "m/s^2", Positive, "gravitational acceleration")                                                   \
  X("env.mu", mu, "1", Positive, "friction coefficient between foot and wall")                                     \
  X("drives.hip.max_speed", hip.max_speed, "rad/s", Positive, "hip no-load speed w0 (5.5)")                       \
  X("drives.hip.current_torque", hip.current_torque, "N m", Positive, "hip current limit Mc (5.6)")               \
  X("drives.hip.braking_torque", hip.braking_torque, "N m", Positive, "hip braking limit Mb (5.6)")               \
  X("drives.hip.stall_torque", hip.stall_torque, "N m", Positive, "hip DC motor line M0 (5.6)")                   \
  X("drives.knee.max_speed", knee.max_speed, "rad/s", Positive, "knee no-load speed w0 (5.5)")                    \
  X("drives.knee.current_torque", knee.current_torque, "N m", Positive, "knee current limit Mc (5.6)")            \
  X("drives.knee.braking_torque", knee.braking_torque, "N m", Positive, "knee braking limit Mb (5.6)")            \
  X("drives.knee.stall_torque", knee.stall_torque, "N m", Positive, "knee DC motor line M0 (5.6)")                \
  X("solver.dv", solver.dv, "m/s", Positive, "velocity step of the scan; exact mode rounds down to it")           \
  X("solver.samples", solver.samples, "1", PositiveInteger, "samples per step, t = n T / samples")                 \
  X("solver.v_max", solver.v_max, "m/s", Positive, "speed cap: reported when no limit binds below it")
// clang-format on
