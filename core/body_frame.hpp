// pipewalker/core/body_frame.hpp — where the legs are in the body frame S (section 1).
//
// The body frame S: x along the pipe axis (forward), y and z across. Leg i works in its own
// frame A_i x_i y_i, rotated from S by G_i (1.1): r_leg = G_i (r_S - A_i). Legs 1-4 lie in
// plane pi1 (xy), legs 5-8 in pi2 (xz). The hips A_i are at x = a (front) or b (rear), at the
// distance d from the axis (1.2). For drawing the robot; the physics works in the leg frames.
#pragma once

#include <array>

#include "core/model.hpp"

namespace pw {

using Vec3 = std::array<double, 3>;               // (x, y, z) [m]
using Rotation = std::array<std::array<double, 3>, 3>;  // row-major 3x3

// G_i of (1.1) for leg i = 0..7 (legs 1..8): S -> leg frame.
const Rotation& leg_rotation(int leg);

// A_i in S (1.2) [m].
Vec3 hip_position(const Model& model, int leg);

// A point (x_i, y_i) of leg i's frame in S: A_i + G_i^T (x_i, y_i, 0) [m].
Vec3 leg_to_body(const Model& model, int leg, double x, double y);

// Hip, knee and foot of leg i at angles (q1, q2) in S: knee l1 (sin q1, -cos q1) and the foot
// by (1.4), both in the leg frame, then moved to S.
struct LegPoints {
  Vec3 hip, knee, foot;
};
LegPoints leg_points(const Model& model, int leg, double q1, double q2);

}  // namespace pw
