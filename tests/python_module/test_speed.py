"""pw.speed equals `pipewalker speed --json`: the paper's tables and random designs with every
parameter varied; the paper's own values where pipewalker reproduces them."""
import csv
import os

import numpy as np
import pytest

from conftest import CONFIGS, DATA, cli_json, set_args, strip_seconds


def read_table(name):
    with open(os.path.join(DATA, name)) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head, body = rows[0], rows[1:]
    return [dict(zip(head, r)) for r in body]


def check_same(pw, path, values):
    job = pw.Job(path, set=values)
    mine = pw.speed(job)
    ref = cli_json("speed", path, "--json", *set_args(values))
    assert strip_seconds(mine) == strip_seconds(ref), values
    assert mine["seconds"] >= 0
    return mine


def test_table1(pw):
    path = os.path.join(CONFIGS, "table1.toml")
    rows = read_table("table1.csv")
    assert len(rows) == 10
    for r in rows:
        got = check_same(pw, path, {"pipe.roll": float(r["alpha"]), "pipe.inclination": float(r["delta"])})
        assert abs(got["V"] - float(r["V"])) < 1e-12


def test_table2(pw):
    path = os.path.join(CONFIGS, "table2.toml")
    rows = read_table("table2.csv")
    assert len(rows) == 100
    for r in rows[::3]:
        got = check_same(pw, path, {"gait.s": float(r["s"]), "gait.x2": float(r["x2"])})
        if r["V"]:
            assert abs(got["V"] - float(r["V"])) < 1e-12 and got["feasible"]
        else:
            assert got["V"] is None and got["status"] == "infeasible" and got["condition"]


def test_table3(pw):
    path = os.path.join(CONFIGS, "table3.toml")
    rows = read_table("table3.csv")
    assert len(rows) == 7
    for r in rows:
        got = check_same(pw, path, {"robot.l2": float(r["l2"]), "gait.s": float(r["s"]), "gait.x2": float(r["x2"])})
        assert abs(got["V"] - float(r["V"])) <= 0.0011  # 6 of 7 equal; 0.244 against 0.245 at l2 = 0.25


def random_design(rng, pw):
    """Every numeric key varied around its default (element keys too, derived ones set)."""
    values = {}
    for k in pw.keys():
        key = k["key"]
        if not k["numeric"] or key in ("gait.x2", "gait.gamma"):
            continue
        default = float(k["default"]) if k["default"] and not k["default"].startswith('"') else None
        if key.startswith("gait.gamma["):
            values[key] = int(rng.choice([1, 1, 1, -1]))
        elif key == "solver.samples":
            values[key] = int(rng.integers(60, 140))
        elif key in ("pipe.inclination", "pipe.roll"):
            values[key] = float(rng.uniform(-0.8, 0.8))
        elif key == "gait.tau_ratio":
            values[key] = float(rng.uniform(0.01, 0.05))
        elif key.startswith("gait.x2["):
            values[key] = float(rng.uniform(0.0, 0.12))
        elif key == "robot.a2":
            values[key] = float(rng.uniform(0.06, 0.09))
        elif key == "robot.b2":
            values[key] = float(rng.uniform(-0.01, 0.01))
        elif key == "mass.I2":
            values[key] = float(rng.uniform(0.006, 0.009))
        elif key == "gait.lift":
            values[key] = float(rng.uniform(0.02, 0.05))
        elif key in ("robot.b1",):
            values[key] = float(rng.uniform(-0.01, 0.01))
        elif default is not None and default != 0.0:
            values[key] = float(default * rng.uniform(0.9, 1.1))
    values["solver.kappa"] = str(rng.choice(["quarter", "minmax"]))
    return values


def test_random_designs_every_parameter(pw):
    rng = np.random.default_rng(20261215)
    numeric = {k["key"] for k in pw.keys() if k["numeric"] and k["key"] not in ("gait.x2", "gait.gamma")}
    path = os.path.join(CONFIGS, "example1.toml")
    statuses = set()
    for i in range(12):
        values = random_design(rng, pw)
        assert numeric <= set(values), numeric - set(values)
        got = check_same(pw, path, values)
        statuses.add(got["status"])
        job = pw.Job(path, set=values)
        for key in numeric:  # the job carries the value set, bit for bit
            assert job[key] == float(values[key]), key
    assert "feasible" in statuses


def test_scan_mode(pw):
    path = os.path.join(CONFIGS, "example1.toml")
    got = check_same(pw, path, {"solver.mode": "scan", "solver.samples": 40})
    assert got["mode"] == "scan" and got["V_exact"] is None and got["V"] > 0


def test_defaults_job_is_example1(pw):
    """pw.Job() (no file) is the defaults: the paper's Example 1 with docs/MODEL.md's corrections."""
    assert strip_seconds(pw.speed(pw.Job())) == strip_seconds(pw.speed(pw.Job(os.path.join(CONFIGS, "example1.toml"))))
    assert pw.speed()["V"] == 0.079
