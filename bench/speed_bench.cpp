// One design's V: exact mode against the paper's scan, and the kinematic pass alone (the floor
// exact mode is measured against). Run: build/bench/speed_bench  (see README for figures).
#include <benchmark/benchmark.h>

#include <vector>

#include "core/speed_limit.hpp"
#include "core/step.hpp"

namespace {

pw::Design gait(double s, double x2) {
  pw::Design d;
  d.s = s;
  d.x2 = {x2, x2, x2, x2};
  return d;
}

// The 48 feasible designs of the paper's Table 2 (l2 = 0.15).
std::vector<pw::Model> table2_models(pw::SpeedMode mode, pw::KappaRule kappa = pw::KappaRule::Quarter) {
  std::vector<pw::Model> out;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      pw::Design d = gait(0.01 + 0.05 * i, 0.14 - 0.03 * j);
      d.solver.mode = mode;
      d.solver.kappa = kappa;
      pw::Model m = pw::make_model(d);
      if (pw::max_speed(m).status != pw::SpeedStatus::Infeasible) out.push_back(m);
    }
  return out;
}

void BM_Example1_KinematicPass(benchmark::State& state) {
  const pw::Model m = pw::make_model(gait(0.30, 0.08));
  pw::SpeedWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(pw::kinematic_pass(m, ws));
}
// V, V_exact and the binding limit (what a sweep stores).
void BM_Example1_Exact(benchmark::State& state) {
  const pw::Model m = pw::make_model(gait(0.30, 0.08));
  pw::SpeedWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(pw::max_speed_exact(m, ws, {.margins = false}).V_exact);
}
// The same plus every joint's margin at V_exact (what `pipewalker speed` prints).
void BM_Example1_ExactWithMargins(benchmark::State& state) {
  const pw::Model m = pw::make_model(gait(0.30, 0.08));
  pw::SpeedWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(pw::max_speed_exact(m, ws, {.margins = true}).V_exact);
}
// kappa "minmax" (4.22) chosen per instant: compare with BM_Example1_Exact (kappa 1/4).
void BM_Example1_ExactMinMax(benchmark::State& state) {
  pw::Design d = gait(0.30, 0.08);
  d.solver.kappa = pw::KappaRule::MinMax;
  const pw::Model m = pw::make_model(d);
  pw::SpeedWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(pw::max_speed_exact(m, ws, {.margins = false}).V_exact);
}
void BM_Example1_Scan(benchmark::State& state) {
  const pw::Model m = pw::make_model(gait(0.30, 0.08));
  for (auto _ : state) benchmark::DoNotOptimize(pw::max_speed_scan(m).V);
}
// Per design, averaged over Table 2's 48 feasible designs.
// One step at V into a row's arrays (what a sweep of trajectories "all" stores per design): the
// time-domain step (the paper's simulation, sample by sample) and the step from the tables.
void step_at_V(benchmark::State& state, bool scaled) {
  const pw::Model m = pw::make_model(gait(0.30, 0.08));
  pw::SpeedWorkspace ws;
  const double V = pw::max_speed(m, ws).V;
  pw::StepTrajectory st = pw::empty_step(m, V);
  const pw::StepSpans row = pw::spans_of(st);
  for (auto _ : state)
    benchmark::DoNotOptimize(scaled ? pw::scaled_step(m, V, row, ws) : pw::simulate_step(m, V, row));
}
void BM_Example1_StepTimeDomain(benchmark::State& state) { step_at_V(state, false); }
void BM_Example1_StepScaled(benchmark::State& state) { step_at_V(state, true); }

void BM_Table2_KinematicPass(benchmark::State& state) {
  const auto models = table2_models(pw::SpeedMode::Exact);
  pw::SpeedWorkspace ws;
  for (auto _ : state)
    for (const auto& m : models) benchmark::DoNotOptimize(pw::kinematic_pass(m, ws));
  state.SetItemsProcessed(state.iterations() * long(models.size()));
}
void BM_Table2_Exact(benchmark::State& state) {
  const auto models = table2_models(pw::SpeedMode::Exact);
  pw::SpeedWorkspace ws;
  for (auto _ : state)
    for (const auto& m : models) benchmark::DoNotOptimize(pw::max_speed_exact(m, ws, {.margins = false}).V_exact);
  state.SetItemsProcessed(state.iterations() * long(models.size()));
}
void BM_Table2_ExactMinMax(benchmark::State& state) {
  const auto models = table2_models(pw::SpeedMode::Exact, pw::KappaRule::MinMax);
  pw::SpeedWorkspace ws;
  for (auto _ : state)
    for (const auto& m : models) benchmark::DoNotOptimize(pw::max_speed_exact(m, ws, {.margins = false}).V_exact);
  state.SetItemsProcessed(state.iterations() * long(models.size()));
}
void BM_Table2_Scan(benchmark::State& state) {
  const auto models = table2_models(pw::SpeedMode::Scan);
  for (auto _ : state)
    for (const auto& m : models) benchmark::DoNotOptimize(pw::max_speed_scan(m).V);
  state.SetItemsProcessed(state.iterations() * long(models.size()));
}

BENCHMARK(BM_Example1_KinematicPass)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Example1_Exact)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Example1_ExactWithMargins)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Example1_ExactMinMax)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Example1_Scan)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Example1_StepTimeDomain)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Example1_StepScaled)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Table2_KinematicPass)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Table2_Exact)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Table2_ExactMinMax)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Table2_Scan)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
