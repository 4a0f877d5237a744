#!/usr/bin/python3
"""The four design questions (configs/questions/, README "Design questions") answered side by side
in one run: (a) pipewalker's answer through the Python API (pw.optimize, pw.pareto on the job
file), (b) the hand-written way a user takes without [scenarios], [optimize] goals and pareto:

  Q1, Q2  SciPy minimax on pw.speed_many (the scenario keys set per call by hand): Nelder-Mead from
          the job's starts, and differential_evolution (vectorised: a generation per call)
  Q3      a bisection on the motor factor with SciPy Nelder-Mead maximising V_exact inside, and
          SciPy's COBYLA minimising the factor subject to V_exact >= 0.2 (the bounds as constraints)
  Q4      Optuna's NSGA-II sampler (seeded, constrained through constraints_func) on pw.speed_many,
          a generation per call, with as many evaluations as pipewalker's pareto

Per question: the answer (point, value), wall time and evaluations (designs; each design in k
scenarios costs k speed evaluations); for Q4 the hypervolume of both fronts against one reference
point. Every random seed is printed. Not a test: a benchmark.

    PYTHONPATH=build/python /usr/bin/python3 bench/questions_compare.py [--quick] [--threads N]
"""
import argparse
import os
import sys
import tempfile
import time
import tomllib
import warnings

import numpy as np

import pipewalker as pw

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
Q = os.path.join(ROOT, "configs", "questions")
DESIGN = ["robot.l2", "gait.s", "gait.x2"]
BOUNDS = [(0.13, 0.25), (0.02, 0.60), (-0.30, 0.30)]  # the bounds
MOTOR = (0.2, 2.0)
SEED = 1996
TARGET = 0.2

# The scenarios written out by hand, as a user without [scenarios] would (checked against the job's).
TABLE1 = [(r, d) for r in (0.0, np.pi / 4) for d in (-np.pi / 2, -np.pi / 4, 0.0, np.pi / 4, np.pi / 2)]
RADII = [(r, d) for r in np.round(0.35 + 0.005 * np.arange(11), 10) for d in (-np.pi / 2, 0.0, np.pi / 2)]
SCENARIOS = {"Q1": (("pipe.roll", "pipe.inclination"), TABLE1), "Q2": (("pipe.radius", "pipe.inclination"), RADII)}


def table(path, name):
    """A table of the job file as written (its starts, its pareto settings)."""
    with open(path, "rb") as f:
        return tomllib.load(f)[name]


class Counter:
    """A design-evaluation counter around pw.speed_many (designs, not scenario evaluations)."""

    def __init__(self, job, threads):
        self.job, self.threads, self.designs = job, threads, 0

    def v_exact(self, values):
        """V_exact per design (0 where it cannot walk, as pipewalker's expressions count it)."""
        n = len(next(iter(values.values())))
        self.designs += n
        ds = pw.speed_many(self.job, values, threads=self.threads)
        return np.where(ds.feasible.values == 1, ds.V_exact.values, 0.0)


def worst_case(counter, keys, scenarios, X):
    """min over the scenarios of V_exact for designs X (n, 3): one speed_many call of n x k designs."""
    X = np.atleast_2d(X)
    n, k = len(X), len(scenarios)
    vals = {key: np.repeat(X[:, i], k) for i, key in enumerate(DESIGN)}
    sc = np.array(scenarios, dtype=float)  # (k, 2)
    for j, key in enumerate(keys):
        vals[key] = np.tile(sc[:, j], n)
    v = counter.v_exact(vals).reshape(n, k)
    counter.designs -= n * k - n  # count designs, as pipewalker does (each in k scenarios)
    return v.min(axis=1)


def point_text(p):
    return "(" + ", ".join(f"{k.split('.')[-1]} {v:.4f}" if isinstance(v, float) else f"{k} {v}"
                           for k, v in p.items()) + ")"


def row(rows, q, way, point, value, seconds, designs, note=""):
    rows.append((q, way, point, value, seconds, designs, note))
    print(f"  {way:<52} {value:.9f}  {point_text(point):<58} {seconds:7.2f} s {designs:>9,} designs {note}", flush=True)


def pipewalker_optimize(rows, q, path):
    t = time.perf_counter()
    r = pw.optimize(pw.Job(path), output=False).attrs["result"]
    s = time.perf_counter() - t
    value = r["objective"]["value"]
    row(rows, q, "pipewalker optimize (" + r["method"] + ")", r["point"], value, s, r["evaluations"],
        f"V_exact {r['V_exact']:.7f}")
    return r


def minimax(rows, q, path, quick, threads):
    job = pw.Job(path)
    keys, scenarios = SCENARIOS[q]
    # The hand-written scenario list is the job's (so both ways answer the same question).
    one = pw.speed_many(job, {k: [b[0]] for k, b in zip(DESIGN, BOUNDS)})
    for j, key in enumerate(keys):
        assert np.array_equal(one[key].values, np.array([s[j] for s in scenarios])), key
    r = pipewalker_optimize(rows, q, path)
    plain = Counter(pw.Job(), threads)  # the defaults, no [scenarios]: the keys set per call
    check = worst_case(plain, keys, scenarios, [[r["point"][k] for k in DESIGN]])[0]
    print(f"    pipewalker's point by hand (speed_many, scenario keys set per call): {check!r}"
          f" ({'equal' if check == r['V_exact'] else 'DIFFERENT'})")
    from scipy.optimize import differential_evolution, minimize

    # Nelder-Mead from the job's starts, the best kept.
    c = Counter(pw.Job(), threads)
    t = time.perf_counter()
    best = None
    for x0 in table(path, "optimize")["starts"]:
        res = minimize(lambda x: -worst_case(c, keys, scenarios, [x])[0], np.array(x0, dtype=float),
                       method="Nelder-Mead", bounds=BOUNDS,
                       options={"xatol": 1e-6, "fatol": 1e-9, "maxfev": 300 if quick else 2000})
        if best is None or res.fun < best.fun:
            best = res
    row(rows, q, "SciPy Nelder-Mead (same starts)", dict(zip(DESIGN, best.x)), -best.fun,
        time.perf_counter() - t, c.designs)

    # Differential evolution, a generation per speed_many call.
    c = Counter(pw.Job(), threads)
    t = time.perf_counter()
    seed = SEED + (1 if q == "Q1" else 2)
    res = differential_evolution(lambda X: -worst_case(c, keys, scenarios, np.asarray(X).T), BOUNDS,
                                 seed=seed, vectorized=True, updating="deferred", polish=False,
                                 maxiter=60 if quick else 300, popsize=15, tol=1e-10)
    row(rows, q, f"SciPy differential_evolution (seed {seed})", dict(zip(DESIGN, res.x)), -res.fun,
        time.perf_counter() - t, c.designs)


def smallest_motor(rows, quick, threads):
    path = os.path.join(Q, "smallest-motor.toml")
    r = pipewalker_optimize(rows, "Q3", path)
    from scipy.optimize import minimize
    job = pw.Job(path)
    starts = [np.array(s, dtype=float) for s in table(path, "optimize")["starts"]]

    def v_exact(c, m, X):  # clipped to the bounds: COBYLA steps outside them (its bound constraints hold at the end)
        X = np.clip(np.atleast_2d(X), [b[0] for b in BOUNDS], [b[1] for b in BOUNDS])
        vals = {k: X[:, i] for i, k in enumerate(DESIGN)}
        vals["define.motor"] = np.full(len(X), float(np.clip(m, *MOTOR)))
        return c.v_exact(vals)

    # (b1) bisection on the motor factor; inside, Nelder-Mead maximises V_exact from the starts.
    c = Counter(job, threads)
    t = time.perf_counter()
    lo, hi, tol = MOTOR[0], MOTOR[1], 1e-3 if quick else 1e-4
    found = None
    while hi - lo > tol:
        m = 0.5 * (lo + hi)
        best = None
        for x0 in starts:
            res = minimize(lambda x: -v_exact(c, m, x)[0], x0[1:], method="Nelder-Mead", bounds=BOUNDS,
                           options={"xatol": 1e-6, "fatol": 1e-9, "maxfev": 200 if quick else 600})
            if best is None or res.fun < best.fun:
                best = res
        if -best.fun >= TARGET:
            hi, found = m, (best.x, -best.fun)
        else:
            lo = m
    point = {"define.motor": hi, **dict(zip(DESIGN, found[0]))}
    row(rows, "Q3", "bisection + SciPy Nelder-Mead inside", point, hi, time.perf_counter() - t, c.designs,
        f"V_exact {found[1]:.7f}")

    # (b2) SciPy COBYLA: minimise the factor subject to V_exact >= 0.2 and the bounds.
    c = Counter(job, threads)
    t = time.perf_counter()
    lower = np.array([MOTOR[0]] + [b[0] for b in BOUNDS])
    upper = np.array([MOTOR[1]] + [b[1] for b in BOUNDS])
    cons = [{"type": "ineq", "fun": lambda x: v_exact(c, x[0], x[1:])[0] - TARGET},
            {"type": "ineq", "fun": lambda x: x - lower}, {"type": "ineq", "fun": lambda x: upper - x}]
    best = None
    for x0 in starts:
        res = minimize(lambda x: x[0], x0, method="COBYLA", constraints=cons,
                       options={"maxiter": 1000 if quick else 4000, "rhobeg": 0.05, "tol": 1e-8})
        v = v_exact(c, res.x[0], res.x[1:])[0]
        if v >= TARGET and np.all(res.x >= lower) and np.all(res.x <= upper) and (best is None or res.x[0] < best[0][0]):
            best = (res.x, v)
    if best is None:
        row(rows, "Q3", "SciPy COBYLA (same starts)", {}, float("nan"), time.perf_counter() - t, c.designs,
            "no start ends feasible (within the bounds with V_exact >= 0.2)")
    else:
        row(rows, "Q3", "SciPy COBYLA (same starts)", dict(zip(["define.motor"] + DESIGN, best[0])), best[0][0],
            time.perf_counter() - t, c.designs, f"V_exact {best[1]:.7f}")
    return r


def hypervolume(front, ref=(0.0, MOTOR[1])):
    """2-D hypervolume of (V_exact, motor) points, V maximised and motor minimised, against ref
    (V 0, motor at its upper bound): the area of the staircase the points dominate."""
    pts = sorted((m, v) for v, m in front if v > ref[0] and m < ref[1])
    area, best = 0.0, ref[0]
    for i, (m, v) in enumerate(pts):
        best = max(best, v)
        area += ((pts[i + 1][0] if i + 1 < len(pts) else ref[1]) - m) * (best - ref[0])
    return area


def dominated_share(a, b):
    """Share of front a's points that a point of front b dominates."""
    b = np.array(b)
    return np.mean([bool(np.any((b[:, 0] >= v) & (b[:, 1] <= m) & ((b[:, 0] > v) | (b[:, 1] < m)))) for v, m in a])


def pareto_front(job, threads):
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        r = pw.pareto(job, output=os.path.join(tmp, "front.h5"), threads=threads).attrs["result"]
        s = time.perf_counter() - t
    return [(f["objectives"]["V_exact"], f["objectives"]["define.motor"]) for f in r["front"]], r, s


def tradeoff(rows, quick, threads):
    path = os.path.join(Q, "motor-tradeoff.toml")
    settings = table(path, "pareto")
    P, G, seed = settings["population"], settings["generations"], settings["seed"]
    # Optuna's NSGA-II sampler slows down with the trials it holds (about 15,600 trials took 240 s
    # here), so it gets fewer than pareto's P (G + 1) designs; pareto is also run with its budget.
    trials = P * (12 if quick else 40)
    runs = [(G, pw.Job(path))] if not quick else []
    runs.append((trials // P - 1, pw.Job(path, set={"pareto.generations": trials // P - 1})))
    fronts = []
    for g, job in runs:
        a, r, s = pareto_front(job, threads)
        fronts.append(a)
        row(rows, "Q4", f"pipewalker pareto (nsga2 {P} x {g}, seed {seed})", {"front points": len(a)},
            hypervolume(a), s, r["evaluations"], f"V_exact up to {max(v for v, _ in a):.4f}")

    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    job = pw.Job(path)
    c = Counter(job, threads)
    t = time.perf_counter()
    sampler = optuna.samplers.NSGAIISampler(population_size=P, seed=SEED,
                                            constraints_func=lambda trial: trial.user_attrs["constraint"])
    study = optuna.create_study(directions=["maximize", "minimize"], sampler=sampler)
    names = ["define.motor"] + DESIGN
    lows, highs = [MOTOR[0]] + [b[0] for b in BOUNDS], [MOTOR[1]] + [b[1] for b in BOUNDS]
    for _ in range(trials // P):  # a generation per speed_many call
        asked = [study.ask() for _ in range(P)]
        X = np.array([[tr.suggest_float(k, lo, hi) for k, lo, hi in zip(names, lows, highs)] for tr in asked])
        v = c.v_exact({k: X[:, i] for i, k in enumerate(names)})
        for tr, vi, xi in zip(asked, v, X):
            tr.set_user_attr("constraint", [0.01 - vi])  # <= 0: walks at >= 0.01 m/s, as the job's
            study.tell(tr, [vi, xi[0]])
    b = [(tr.values[0], tr.values[1]) for tr in study.best_trials if tr.user_attrs["constraint"][0] <= 0]
    row(rows, "Q4", f"Optuna NSGAIISampler ({P} per generation, seed {SEED})", {"front points": len(b)},
        hypervolume(b), time.perf_counter() - t, c.designs, f"V_exact up to {max(v for v, _ in b):.4f}")
    for a, (g, _) in zip(fronts, runs):
        print(f"    against (V_exact 0, motor {MOTOR[1]}): pareto {P} x {g} {hypervolume(a):.6f}, Optuna"
              f" {hypervolume(b):.6f}; Optuna's front points dominated by pareto's: {100 * dominated_share(b, a):.0f} %,"
              f" pareto's by Optuna's: {100 * dominated_share(a, b):.0f} %")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="smaller budgets (SciPy, the bisection, Optuna; pareto at Optuna's only)")
    ap.add_argument("--threads", type=int, default=0, help="TBB threads for every evaluation (0: all cores)")
    args = ap.parse_args()
    print(f"pipewalker {pw.__version__}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}, seeds: "
          f"differential_evolution {SEED + 1} (Q1), {SEED + 2} (Q2); Optuna {SEED}; pareto: the job's "
          f"({table(os.path.join(Q, 'motor-tradeoff.toml'), 'pareto')['seed']})", flush=True)
    rows = []
    t0 = time.perf_counter()
    print("Q1: the fastest design in every orientation of Table 1 (max over l2, s, x2 of the worst V_exact)")
    minimax(rows, "Q1", os.path.join(Q, "every-orientation.toml"), args.quick, args.threads)
    print("Q2: one design for pipes of radius 0.35 to 0.40 m, level and vertical")
    minimax(rows, "Q2", os.path.join(Q, "pipe-radius.toml"), args.quick, args.threads)
    print(f"Q3: the smallest motor factor for V_exact >= {TARGET} m/s")
    smallest_motor(rows, args.quick, args.threads)
    print("Q4: the front V_exact against the motor factor (value: hypervolume)")
    tradeoff(rows, args.quick, args.threads)
    print(f"total {time.perf_counter() - t0:.1f} s")
    print("\n| question | way | answer | wall time | designs |\n|---|---|---|---|---|")
    for q, way, point, value, seconds, designs, note in rows:
        print(f"| {q} | {way} | {value:.9f} {point_text(point)} {note} | {seconds:.2f} s | {designs:,} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
