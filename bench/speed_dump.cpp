// Every number max_speed gives, exactly, for the paper's Table 2 and N seeded random designs: the
// side-by-side check that a change to the core leaves results bit for bit the same.
//   build/bin/speed_dump [N = 5849] [seed = 20261216] > new.txt     (the same with the old binary)
//   diff old.txt new.txt
// One line per design, doubles in hex-float (%a): mode, kappa, samples, dv, status, V, V_exact,
// trials, binding limit, the 16 speed and 16 torque margins; then one step simulated in time at
// half of V_exact (the scalar path: foot law, inverse kinematics, rates, reactions, (2.16)),
// as a 64-bit FNV-1a hash of its arrays, check_limits and closest_limit. The random designs
// (tests/core/random_design.hpp: every parameter, x2 and gamma per pair, both kappa rules) get
// odd and even sample counts, dv of 0.0005, 0.001 and 0.003, a low v_max now and then (capped),
// and every 97th is solved in scan mode.
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "core/limit_use.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "tests/core/random_design.hpp"

namespace {

struct Hash {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  template <class T>
  void add(const std::vector<T>& v) {
    add(v.data(), v.size() * sizeof(T));
  }
};

void dump(long index, const pw::Design& d) {
  const pw::Model m = pw::make_model(d);
  pw::SpeedWorkspace ws;
  const pw::SpeedResult r = pw::max_speed(m, ws);
  std::printf("%ld %d %d %d %a st %d V %a Ve %a tr %d b %d %d %d %d %a |", index, int(d.solver.mode),
              int(d.solver.kappa), d.solver.samples, d.solver.dv, int(r.status), r.V, r.V_exact, r.trials,
              r.binding.leg, r.binding.joint, int(r.binding.condition), r.binding.sample, r.binding.phase);
  for (const auto& leg : r.speed_margin) std::printf(" %a %a", leg[0], leg[1]);
  std::printf(" |");
  for (const auto& leg : r.torque_margin) std::printf(" %a %a", leg[0], leg[1]);
  const double v = r.feasible && std::isfinite(r.V_exact) && r.V_exact > 0.0 ? 0.5 * r.V_exact : 0.05;
  const pw::StepTrajectory step = pw::simulate_step(m, v);
  Hash h;
  for (const auto* a : {&step.t, &step.q, &step.qdot, &step.qddot, &step.torque, &step.foot, &step.reaction}) h.add(*a);
  h.add(step.supporting);
  const pw::LimitsCheck c = pw::check_limits(m, step);
  const pw::ClosestLimit cl = pw::closest_limit(m, step);
  std::printf(" | step %a %d %016" PRIx64 " %d %d %d %d %d | use %d %d %d %a %d\n", v, int(step.ok), h.h, int(c.ok),
              c.sample, c.leg, c.joint, c.condition, cl.sample, cl.leg, cl.joint, cl.at.use, int(cl.at.condition));
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 5849;
  const unsigned seed = argc > 2 ? unsigned(std::strtoul(argv[2], nullptr, 10)) : 20261216u;
  std::printf("# speed_dump: Table 2 (both kappa rules) and %ld random designs, seed %u\n", n, seed);
  long index = 0;
  for (pw::KappaRule k : {pw::KappaRule::Quarter, pw::KappaRule::MinMax})
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) {
        pw::Design d;
        d.s = 0.01 + 0.05 * i;
        d.x2 = {0.14 - 0.03 * j, 0.14 - 0.03 * j, 0.14 - 0.03 * j, 0.14 - 0.03 * j};
        d.solver.kappa = k;
        dump(index++, d);
      }
  std::mt19937 rng(seed);
  static constexpr double kDv[] = {0.001, 0.0005, 0.003};
  for (long i = 0; i < n; ++i) {
    pw::Design d = pw::testing::random_design(rng);
    switch (i % 4) {
      case 0: break;                                                   // 100
      case 1: d.solver.samples = 40 + 2 * int(i % 41); break;          // even
      case 2: d.solver.samples = 41 + 2 * int(i % 41); break;          // odd
      default: d.solver.samples = 101 + 2 * int(i % 13); break;        // odd, above 100
    }
    d.solver.dv = kDv[i % 3];
    if (i % 11 == 5) d.solver.v_max = 0.05;
    if (i % 97 == 13) {
      d.solver.mode = pw::SpeedMode::Scan;
      d.solver.dv = 0.002;
    }
    dump(index++, d);
  }
  return 0;
}
