#!/usr/bin/python3
"""`pipewalker sensitivity` read from Python: the /sensitivity group equals --json, the samples
are scipy's Sobol points mapped onto the bounds (scramble "none"), the bar chart draws the
indices with their intervals in ranked order, and `python3 -m pipewalker.plot sensitivity` writes a PNG."""
import json
import os
import subprocess
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402

import pwtest  # noqa: E402

import pipewalker.results as pr  # noqa: E402
import pipewalker.plot as pp  # noqa: E402

JOB = """
[sensitivity]
method = "sobol"
n = 128
seed = 5
bootstrap = 100
scramble = "none"
parameters = [ { key = "robot.l2", lower = 0.13, upper = 0.25 }, { key = "gait.s", lower = 0.06, upper = 0.48 },
               { key = "gait.x2", lower = -0.21, upper = 0.21 }, { key = "pipe.roll", lower = -0.7, upper = 0.7 } ]
"""


def setUpModule():
    global TMP, OUT, JSON
    TMP = tempfile.mkdtemp(prefix="pw_sens_py_")
    job = os.path.join(TMP, "study.toml")
    with open(job, "w") as f:
        f.write(JOB)
    OUT = os.path.join(TMP, "study.h5")
    proc = pwtest.run([pwtest.executable(), "sensitivity", job, "-o", OUT, "--json", "-q"])
    JSON = json.loads(proc.stdout)


class SensitivityFileTest(unittest.TestCase):
    def test_group_equals_json(self):
        ds = pr.open_sensitivity(OUT)
        self.assertEqual(ds.attrs["method"], "sobol")
        self.assertEqual(ds.attrs["output"], JSON["output"])
        self.assertEqual(int(ds.attrs["evaluations"]), JSON["evaluations"])
        self.assertEqual(int(ds.attrs["evaluations"]), 128 * (4 + 2))
        self.assertAlmostEqual(float(ds.attrs["feasible_fraction"]), JSON["feasible_fraction"], places=15)
        self.assertEqual(sorted(ds["parameter"].values.tolist()), sorted(JSON["parameters"]))
        for key, idx in JSON["parameters"].items():
            for name in ("S1", "S1_conf", "ST", "ST_conf"):
                self.assertEqual(float(ds[name].sel(parameter=key)), idx[name], f"{key} {name}")

    def test_samples_are_scipys_sobol_points_on_the_bounds(self):
        from scipy.stats import qmc
        ds = pr.open_sweep(OUT)
        d, n = 4, 128
        ab = qmc.Sobol(2 * d, scramble=False).random(n + 1)[1:]  # Boost skips the origin
        lower = np.array([0.13, 0.06, -0.21, -0.7])
        upper = np.array([0.25, 0.48, 0.21, 0.7])
        A = lower + ab[:, :d] * (upper - lower)
        keys = ["robot.l2", "gait.s", "gait.x2", "pipe.roll"]
        rows = np.stack([ds[k].values for k in keys], axis=1).reshape(n, d + 2, d)
        np.testing.assert_allclose(rows[:, 0, :], A, rtol=0, atol=1e-15)
        self.assertEqual(ds["V"].dims, ("design",))

    def test_bar_chart(self):
        ds = pr.open_sensitivity(OUT)
        fig = pp.sensitivity(ds)
        ax = fig.axes[0]
        heights = [p.get_height() for p in ax.patches if p.get_gid() == "ST"]
        order = np.argsort(-ds["ST"].values, kind="stable")
        np.testing.assert_array_equal(heights, ds["ST"].values[order])  # ranked by ST
        s1 = [p.get_height() for p in ax.patches if p.get_gid() == "S1"]
        np.testing.assert_array_equal(s1, ds["S1"].values[order])
        # error bars: the intervals' half-widths
        self.assertEqual(len([c for c in ax.containers if c.__class__.__name__ == "BarContainer"]), 2)
        labels = [t.get_text() for t in ax.get_xticklabels()]
        self.assertEqual(len(labels), 4)

    def test_plot_py(self):
        png = os.path.join(TMP, "s.png")
        subprocess.run([*pwtest.PLOT, "sensitivity", OUT, "-o", png], check=True,
                       capture_output=True)
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")


if __name__ == "__main__":
    unittest.main()
