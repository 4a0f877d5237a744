#!/usr/bin/python3
"""The figures of a real sweep and step: valid PNGs, and the data drawn equal the files'."""
import json
import os
import subprocess
import unittest

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

import pwtest  # noqa: E402

import pipewalker.results as pr  # noqa: E402
import pipewalker.plot as pp  # noqa: E402
from pipewalker.plot import CONDITION_LETTERS  # noqa: E402


def setUpModule():
    global FILES, SWEEP, STEP
    FILES = pwtest.fixtures()
    SWEEP = pr.open_sweep(FILES["sweep"])
    STEP = pr.open_step(FILES["step"])


def by_gid(fig, gid):
    found = [a for ax in fig.axes for a in (*ax.lines, *ax.patches, *ax.images) if a.get_gid() == gid]
    if not found:
        raise AssertionError(f"no artist with gid {gid!r}")
    return found[0]


class HeatmapTest(unittest.TestCase):
    def test_heatmap(self):
        fig = pp.heatmap(SWEEP)
        path = pp.save(fig, os.path.join(pwtest.OUT_DIR, "heatmap.png"))
        pwtest.check_image(self, path)
        V = SWEEP["V"].transpose("gait.s", "gait.x2").values
        image = by_gid(fig, "V").get_array()
        self.assertEqual(image.shape, V.shape)
        np.testing.assert_array_equal(np.ma.getmaskarray(image), np.isnan(V))
        np.testing.assert_array_equal(image.filled(np.nan), V)
        ax = fig.axes[0]
        # rows s, columns x2, tick labels the axis values
        self.assertEqual([float(t.get_text()) for t in ax.get_yticklabels()], list(SWEEP["gait.s"].values))
        self.assertEqual([float(t.get_text()) for t in ax.get_xticklabels()], list(SWEEP["gait.x2"].values))
        self.assertIn("[m]", ax.get_xlabel())
        self.assertIn("[m]", ax.get_ylabel())
        self.assertIn("[m/s]", fig.axes[1].get_ylabel())  # colour bar
        hatched = by_gid(fig, "infeasible")
        self.assertEqual(hatched.get_hatch(), "///")
        corners = hatched.get_path().vertices.reshape(-1, 5, 2).min(axis=1)
        self.assertEqual(len(corners), int(np.isnan(V).sum()))
        cells = {(int(round(y + 0.5)), int(round(x + 0.5))) for x, y in corners}
        self.assertEqual(cells, set(zip(*np.nonzero(np.isnan(V)))))
        # each feasible cell: V and the binding code (condition letter, joint, leg)
        texts = {(round(t.get_position()[1]), round(t.get_position()[0])): t.get_text() for t in ax.texts}
        cond = SWEEP["binding_condition_label"].values
        joint = SWEEP["binding_joint_label"].values
        leg = SWEEP["binding_leg"].values
        for i, j in zip(*np.nonzero(np.isfinite(V))):
            value, code = texts[(i, j)].split("\n")
            self.assertEqual(value, f"{V[i, j]:.3f}")
            self.assertEqual(code, CONDITION_LETTERS[cond[i, j]] + joint[i, j][0] + str(leg[i, j]))
        self.assertEqual(len(texts), int(np.isfinite(V).sum()))
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        self.assertTrue(any("infeasible" in t for t in legend))

    def test_more_axes_reduce_to_the_best_or_a_selection(self):
        # a third axis in front: V of Table 2 times 1, 2, 0.5
        factors = [1.0, 2.0, 0.5]
        ds3 = xr.concat([SWEEP.copy() for _ in factors], dim="robot.l2")
        ds3 = ds3.assign_coords({"robot.l2": ("robot.l2", [0.13, 0.15, 0.17], {"units": "m"})})
        ds3["V"] = SWEEP["V"] * xr.DataArray(factors, dims="robot.l2")
        ds3.attrs["axes"] = "robot.l2\ngait.s\ngait.x2"
        V = SWEEP["V"].values
        fig = pp.heatmap(ds3, x="gait.x2", y="gait.s")
        np.testing.assert_array_equal(by_gid(fig, "V").get_array().filled(np.nan), 2 * V)
        self.assertIn("best over robot.l2", fig.axes[0].get_title())
        fig = pp.heatmap(ds3, x="gait.x2", y="gait.s", select={"robot.l2": 0.17})
        np.testing.assert_array_equal(by_gid(fig, "V").get_array().filled(np.nan), 0.5 * V)
        fig = pp.best(ds3)
        np.testing.assert_array_equal(by_gid(fig, "best-V").get_ydata(), np.full(3, np.nanmax(V)) * factors)

    def test_best(self):
        fig = pp.best(SWEEP, reference=None)
        path = pp.save(fig, os.path.join(pwtest.OUT_DIR, "best.png"))
        pwtest.check_image(self, path)
        V = SWEEP["V"].transpose("gait.s", "gait.x2").values
        line = by_gid(fig, "best-V")
        np.testing.assert_array_equal(line.get_xdata(), SWEEP["gait.s"].values)
        np.testing.assert_array_equal(line.get_ydata(), np.nanmax(V, axis=1))
        where = by_gid(fig, "best-gait.x2")
        np.testing.assert_array_equal(where.get_ydata(), SWEEP["gait.x2"].values[np.nanargmax(V, axis=1)])
        self.assertIn("[m/s]", fig.axes[0].get_ylabel())
        self.assertIn("[m]", fig.axes[0].get_xlabel())

    def test_best_with_a_reference(self):
        fig = pp.best(SWEEP, axis="gait.s", reference={"x": [0.3], "V": [0.087], "label": "paper"})
        labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
        self.assertIn("paper", labels)
        csv = os.path.join(pwtest.OUT_DIR, "reference.csv")
        with open(csv, "w") as fh:
            fh.write("# a comment\ns,V\n0.01,0.006\n0.06,\n0.26,0.085\n")
        fig = pp.best(SWEEP, reference=csv)
        ref = [ln for ln in fig.axes[0].lines if ln.get_label() == "reference.csv"][0]
        np.testing.assert_array_equal(ref.get_xdata(), [0.01, 0.26])
        np.testing.assert_array_equal(ref.get_ydata(), [0.006, 0.085])
        with self.assertRaises(ValueError):  # no column "x2"
            pp.best(SWEEP, axis="gait.x2", reference=csv)


class StepPlotsTest(unittest.TestCase):
    def test_envelope(self):
        fig = pp.envelope(STEP)
        path = pp.save(fig, os.path.join(pwtest.OUT_DIR, "envelope.png"))
        pwtest.check_image(self, path)
        qdot, M, t = STEP["qdot"].values, STEP["torque"].values, STEP["t"].values
        for leg in range(1, 9):
            for j in (0, 1):
                ph = by_gid(fig, f"phase:{leg}:{j}")
                np.testing.assert_array_equal(ph.get_xdata(), qdot[:, leg - 1, j])
                np.testing.assert_array_equal(ph.get_ydata(), M[:, leg - 1, j])
                np.testing.assert_array_equal(by_gid(fig, f"qdot:{leg}:{j}").get_xdata(), t)
                np.testing.assert_array_equal(by_gid(fig, f"qdot:{leg}:{j}").get_ydata(), qdot[:, leg - 1, j])
                np.testing.assert_array_equal(by_gid(fig, f"torque:{leg}:{j}").get_ydata(), M[:, leg - 1, j])
        p = pr.design_params(STEP)
        for j, name in enumerate(("hip", "knee")):
            poly = by_gid(fig, f"envelope:{j}").get_xy()
            w0, Mc = p[f"drives.{name}.max_speed"], p[f"drives.{name}.current_torque"]
            Mb, M0 = p[f"drives.{name}.braking_torque"], p[f"drives.{name}.stall_torque"]
            self.assertAlmostEqual(poly[:, 0].max(), w0)
            self.assertAlmostEqual(poly[:, 0].min(), -w0)
            self.assertAlmostEqual(poly[:, 1].max(), Mb)
            self.assertIn([w0 * (1 - Mc / M0), Mc], poly.tolist())
            # every sample of the step at V is inside the envelope: |q'| <= w0
            self.assertTrue((np.abs(qdot[..., j]) <= w0 * (1 + 1e-9)).all())
        # the binding point: a sample of the file, at (almost) 100% of a limit, not beyond
        b = pr.binding_point(STEP)
        star = by_gid(fig, "binding")
        self.assertEqual(star.get_xdata()[0], qdot[b["sample"], b["leg"] - 1, b["joint"]])
        self.assertEqual(star.get_ydata()[0], M[b["sample"], b["leg"] - 1, b["joint"]])
        self.assertLessEqual(b["use"], 1.0 + 1e-9)
        self.assertGreater(b["use"], 0.9)
        use = np.max([pr.limit_use(STEP, j, qdot[..., j], M[..., j])[0] for j in (0, 1)])
        self.assertAlmostEqual(use, b["use"], places=12)
        for ax in fig.axes:
            self.assertIn("[", ax.get_ylabel())

    def test_binding_point_agrees_with_pipewalker_speed(self):
        proc = subprocess.run([pwtest.executable(), "speed", os.path.join(pwtest.SOURCE_DIR, "configs/paper/example1.toml"),
                               "--json"], capture_output=True, text=True, check=True)
        ref = json.loads(proc.stdout)
        self.assertAlmostEqual(ref["V"], STEP.attrs["speed"], places=12)
        b = pr.binding_point(STEP)
        self.assertEqual(b["leg"], ref["binding"]["leg"])
        self.assertEqual(["hip", "knee"][b["joint"]], ref["binding"]["joint"])
        self.assertEqual(b["condition"], ref["binding"]["condition"])
        self.assertAlmostEqual(b["phase"], ref["binding"]["phase"], delta=0.011)

    def test_envelope_of_a_sweep_trajectory(self):
        step = pr.design_step(FILES["sweep"])
        fig = pp.envelope(step)
        pwtest.check_image(self, pp.save(fig, os.path.join(pwtest.OUT_DIR, "envelope_best_design.png")))
        b = pr.binding_point(step)
        self.assertEqual(b["leg"], step.attrs["binding_leg"])
        self.assertEqual(b["joint"], step.attrs["binding_joint"])
        self.assertLessEqual(b["use"], 1.0 + 1e-9)
        # found from the step alone, without the sweep's binding fields: the same limit
        bare = step.copy()
        bare.attrs = {k: v for k, v in step.attrs.items() if not k.startswith("binding")}
        b2 = pr.binding_point(bare)
        self.assertEqual((b2["leg"], b2["joint"]), (step.attrs["binding_leg"], step.attrs["binding_joint"]))
        self.assertEqual(b2["condition"], pr.CODE_LABELS["binding_condition"][step.attrs["binding_condition"]])
        self.assertAlmostEqual(b2["phase"], step.attrs["binding_phase"], delta=0.011)

    def test_reactions(self):
        fig = pp.reactions(STEP)
        path = pp.save(fig, os.path.join(pwtest.OUT_DIR, "reactions.png"))
        pwtest.check_image(self, path)
        R = STEP["reaction"].values
        for leg in range(1, 9):
            for c, name in enumerate(("F", "N", "Phi")):
                line = by_gid(fig, f"reaction:{name}:{leg}")
                np.testing.assert_array_equal(line.get_xdata(), STEP["t"].values)
                np.testing.assert_array_equal(line.get_ydata(), R[:, leg - 1, c])
            use = by_gid(fig, f"friction:{leg}").get_ydata()
            self.assertTrue((use[np.isfinite(use)] <= 1.0 + 1e-9).all())  # within the friction cone
        sup = STEP["supporting"].values.astype(bool)
        self.assertTrue((R[~sup] == 0).all())  # swinging legs carry no force


if __name__ == "__main__":
    unittest.main()
