#!/usr/bin/python3
"""`pipewalker uncertainty` read from Python: pipewalker.results.open_uncertainty gives the
/uncertainty group with each design's analysed output `y`; its quantiles and exceedances are
the samples' (numpy's type-7 quantiles); the plot draws the histogram, one line per quantile, the
exceedance curve through the thresholds' estimates; `python3 -m pipewalker.plot uncertainty`
writes a PNG."""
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
[uncertainty]
n = 2048
seed = 9
thresholds = [0.05, 0.079]
quantiles = [0.05, 0.5, 0.95]
parameters = [
  { key = "robot.l2", distribution = "triangular", lower = 0.13, mode = 0.2, upper = 0.26 },
  { key = "gait.x2", distribution = "normal", mean = 0.08, sd = 0.02, lower = -0.05, upper = 0.2 },
  { key = "mass.m", distribution = "lognormal", median = 5, log_sd = 0.1 },
]
"""


def setUpModule():
    global TMP, OUT, JSON
    TMP = tempfile.mkdtemp(prefix="pw_unc_py_")
    job = os.path.join(TMP, "study.toml")
    with open(job, "w") as f:
        f.write(JOB)
    OUT = os.path.join(TMP, "study.h5")
    proc = pwtest.run([pwtest.executable(), "uncertainty", job, "-o", OUT, "--json", "-q"])
    JSON = json.loads(proc.stdout)


class UncertaintyFileTest(unittest.TestCase):
    def test_group_is_the_json_and_the_samples(self):
        ds = pr.open_uncertainty(OUT)
        self.assertEqual(ds.attrs["output"], "V_exact")
        stat = dict(zip(ds["statistic"].values.tolist(), ds["statistic_value"].values))
        self.assertEqual(stat["P_walk"], JSON["P_walk"]["value"])
        y = ds["y"].values
        self.assertEqual(y.shape, (2048,))
        walking = int(ds.attrs["walking"])
        self.assertGreater(walking, 1000)
        self.assertLess(walking, 2048)
        self.assertEqual(np.count_nonzero(y > 0), walking)  # designs that cannot walk count 0
        self.assertAlmostEqual(stat["mean"], float(np.mean(y)), places=15)
        for p in (0.05, 0.5, 0.95):
            self.assertAlmostEqual(float(ds.quantile_value.sel(quantile=p)), float(np.quantile(y, p)), places=15)
        for t in (0.05, 0.079):
            self.assertEqual(float(ds.exceedance.sel(threshold=t)), float(np.mean(y >= t)))
        self.assertEqual(ds.attrs["distributions"].splitlines()[0][:30], '{ distribution = "triangular",')

    def test_plot(self):
        ds = pr.open_uncertainty(OUT)
        fig = pp.uncertainty(ds)
        hist_ax, curve_ax = fig.axes[:2]
        bars = [p for p in hist_ax.patches if p.get_gid() == "histogram"]
        self.assertEqual(sum(p.get_height() for p in bars), int(np.count_nonzero(ds["y"].values > 0)))
        lines = {l.get_gid(): l for l in hist_ax.lines if l.get_gid()}
        for p in (0.05, 0.5, 0.95):
            self.assertEqual(lines[f"quantile:{p:g}"].get_xdata()[0], float(ds.quantile_value.sel(quantile=p)))
        curve = [l for l in curve_ax.lines if l.get_gid() == "exceedance"][0]
        x, yv = curve.get_xdata(), curve.get_ydata()
        for t in (0.05, 0.079):
            k = np.searchsorted(x, t, side="left")
            self.assertAlmostEqual(yv[k], float(ds.exceedance.sel(threshold=t)), places=12)
        marks = [l for l in curve_ax.lines if (l.get_gid() or "").startswith("threshold:")]
        self.assertEqual(len(marks), 2)

    def test_an_expression_output_is_stored_per_design_and_plots(self):
        # `output` as an expression: its per-design values come from the file (the C++ analysis
        # evaluated it), equal 1000 V_exact of the walking designs and 0 elsewhere, and plot.
        job = os.path.join(TMP, "expr.toml")
        with open(job, "w") as f:
            f.write(JOB.replace("[uncertainty]\n", '[uncertainty]\noutput = "1000 * V_exact"\n'))
        out = os.path.join(TMP, "expr.h5")
        pwtest.run([pwtest.executable(), "uncertainty", job, "-o", out, "--json", "-q"])
        ds = pr.open_uncertainty(out)
        self.assertEqual(ds.attrs["output"], "1000 * V_exact")
        self.assertEqual(ds["y"].dims, ("design",))
        np.testing.assert_array_equal(ds["y"].values, 1000 * pr.open_uncertainty(OUT)["y"].values)
        stat = dict(zip(ds["statistic"].values.tolist(), ds["statistic_value"].values))
        self.assertAlmostEqual(stat["mean"], float(np.mean(ds["y"].values)), delta=1e-9 * stat["mean"])
        fig = pp.uncertainty(ds)
        bars = [p for p in fig.axes[0].patches if p.get_gid() == "histogram"]
        self.assertEqual(sum(p.get_height() for p in bars), int(np.count_nonzero(ds["y"].values > 0)))

    def test_plot_command(self):
        png = os.path.join(TMP, "u.png")
        subprocess.run([*pwtest.PLOT, "uncertainty", OUT, "-o", png], check=True,
                       capture_output=True)
        with open(png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        bad = subprocess.run([*pwtest.PLOT, "uncertainty", os.path.join(TMP, "none.h5")],
                             capture_output=True, text=True)
        self.assertEqual(bad.returncode, 2)


if __name__ == "__main__":
    unittest.main()
