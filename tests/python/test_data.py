#!/usr/bin/python3
"""pipewalker.results' readers against real pipewalker files, compared with a raw h5py read."""
import os
import subprocess
import unittest

import h5py
import numpy as np

import pwtest

import pipewalker.results as pr
import pipewalker.plot as pp


def setUpModule():
    global FILES
    FILES = pwtest.fixtures()


class SweepTest(unittest.TestCase):
    def setUp(self):
        self.path = FILES["sweep"]
        self.ds = pr.open_sweep(self.path)

    def test_axes_and_values_match_the_file(self):
        with h5py.File(self.path, "r") as f:
            axes = f.attrs["axes"]
            axes = (axes.decode() if isinstance(axes, bytes) else axes).splitlines()
            self.assertEqual(pr.sweep_axes(self.ds), axes)
            self.assertEqual(axes, ["gait.s", "gait.x2"])  # configs/paper/table2.toml
            for key in axes:
                np.testing.assert_array_equal(self.ds[key].values, f[key][()])
                self.assertEqual(self.ds[key].attrs["units"], "m")
            for name in ("V", "V_exact", "status", "binding_leg", "binding_joint", "binding_condition",
                         "binding_phase", "feasible"):
                self.assertEqual(self.ds[name].dims, tuple(axes), name)
                np.testing.assert_array_equal(self.ds[name].values, f[name][()], err_msg=name)
        self.assertEqual(self.ds["V"].shape, (10, 10))
        self.assertEqual(self.ds["V"].attrs["units"], "m/s")

    def test_labels_decode_the_codes(self):
        words = {"status": pr.CODE_LABELS["status"], "binding_joint": pr.CODE_LABELS["binding_joint"],
                 "binding_condition": pr.CODE_LABELS["binding_condition"]}
        for name, table in words.items():
            codes = self.ds[name].values.ravel()
            labels = self.ds[name + "_label"].values.ravel()
            self.assertEqual([table[int(c)] for c in codes], list(labels), name)
        infeasible = self.ds["status_label"].values == "infeasible"
        self.assertTrue(infeasible.any() and (~infeasible).any())
        np.testing.assert_array_equal(infeasible, np.isnan(self.ds["V"].values))
        self.assertTrue((self.ds["binding_condition_label"].values[infeasible] == "none").all())
        self.assertTrue((self.ds["binding_condition_label"].values[~infeasible] != "none").all())

    def test_list_designs(self):
        rows = pr.list_designs(self.ds)
        V = self.ds["V"].values
        self.assertEqual(len(rows), V.size)
        for row in rows:
            i, j = np.unravel_index(row["index"], V.shape)
            self.assertEqual(row["gait.s"], self.ds["gait.s"].values[i])
            self.assertEqual(row["gait.x2"], self.ds["gait.x2"].values[j])
            np.testing.assert_equal(row["V"], V[i, j])
            self.assertEqual(row["binding_condition"], self.ds["binding_condition_label"].values[i, j])
            self.assertEqual(row["binding_leg"], int(self.ds["binding_leg"].values[i, j]))
        feasible = pr.list_designs(self.path, feasible_only=True, sort_by="V")
        self.assertEqual(len(feasible), int(np.isfinite(V).sum()))
        self.assertEqual(feasible[0]["V"], np.nanmax(V))
        self.assertEqual([r["V"] for r in feasible], sorted((r["V"] for r in feasible), reverse=True))
        self.assertEqual(len(pr.list_designs(self.ds, sort_by="V", limit=3)), 3)

    def test_design_step(self):
        with h5py.File(self.path, "r") as f:
            stored = f["trajectories/design"][()]
            q = f["trajectories/q"][()]
            speed = f["trajectories/speed"][()]
        self.assertGreater(len(stored), 0)
        first = pr.design_step(self.path)
        self.assertEqual(first.attrs["index"], stored[0])
        self.assertEqual(first.sizes["sample"], 101)
        self.assertEqual(first["q"].dims, ("sample", "leg", "joint"))
        np.testing.assert_array_equal(first["q"].values, q[0])
        V = self.ds["V"].values.ravel()
        self.assertEqual(first.attrs["speed"], speed[0])
        self.assertEqual(first.attrs["speed"], V[stored[0]])
        self.assertEqual(first.attrs["speed"], np.nanmax(V))  # trajectories = "best": best first
        self.assertAlmostEqual(first.attrs["period"], first["t"].values[-1], places=12)
        # the same design by index, by per-axis index and by axis values
        last = int(stored[-1])
        i, j = np.unravel_index(last, self.ds["V"].shape)
        by_index = pr.design_step(self.path, last)
        by_multi = pr.design_step(self.path, (i, j))
        by_values = pr.design_step(self.path, {"gait.s": float(self.ds["gait.s"][i]),
                                               "gait.x2": float(self.ds["gait.x2"][j])})
        for other in (by_multi, by_values):
            np.testing.assert_array_equal(other["torque"].values, by_index["torque"].values)
        np.testing.assert_array_equal(by_index["q"].values, q[-1])
        self.assertEqual(by_index.attrs["design.gait.s"], float(self.ds["gait.s"][i]))
        self.assertEqual(by_index.attrs["design.gait.x2[0]"], float(self.ds["gait.x2"][j]))
        self.assertAlmostEqual(by_index.attrs["step_length"], float(self.ds["gait.s"][i]), places=9)
        not_stored = sorted(set(range(V.size)) - set(stored.tolist()))[0]
        with self.assertRaises(LookupError):
            pr.design_step(self.path, not_stored)
        with self.assertRaises(KeyError):
            pr.design_step(self.path, {"gait.s": 0.123456, "gait.x2": 0.08})


    def test_design_step_reads_the_stored_design_values(self):
        """design.<key> of a sweep trajectory come from /trajectories/design_values and
        derived_values; a file without them (older pipewalker) falls back to rebuilding the
        values from the job, which must agree."""
        import shutil
        import tempfile
        import warnings
        with h5py.File(self.path, "r") as f:
            g = f["trajectories"]
            stored = g["design"][()]
            keys = [k.decode() for k in g["parameter"][()]]
            values = g["design_values"][()]
            derived = [k.decode() for k in g["derived"][()]]
            derived_values = g["derived_values"][()]
        row = len(stored) - 1
        step = pr.design_step(self.path, int(stored[row]))
        p = pr.design_params(step)
        for k, key in enumerate(keys):
            np.testing.assert_equal(p[key] if "[" in key or key not in ("gait.x2", "gait.gamma")
                                    else p[key][0], values[row, k], err_msg=key)
        np.testing.assert_array_equal(p["gait.x2"], [p[f"gait.x2[{k}]"] for k in range(4)])
        for k, key in enumerate(derived):
            self.assertEqual(p[key], derived_values[row, k], key)
        self.assertTrue(np.isnan(p["mass.I2"]))  # derived, not set: the value is in p["I2"]
        with tempfile.TemporaryDirectory() as tmp:
            old = os.path.join(tmp, "old.h5")
            shutil.copy(self.path, old)
            with h5py.File(old, "r+") as f:
                g = f["trajectories"]
                for name, scale in (("design_values", "parameter"), ("derived_values", "derived")):
                    g[name].dims[0].detach_scale(g["design"])
                    g[name].dims[1].detach_scale(g[scale])
                    del g[name], g[scale]
            # a file from before design_values is refused with a clear message (no model code
            # in Python to rebuild the design from the job)
            with self.assertRaisesRegex(ValueError, "older pipewalker.*re-run the sweep"):
                pr.design_step(old, int(stored[row]))


class StepTest(unittest.TestCase):
    def setUp(self):
        self.path = FILES["step"]
        self.step = pr.open_step(self.path)

    def test_matches_the_file(self):
        st = self.step
        self.assertEqual(st.attrs["kind"], "step")
        self.assertAlmostEqual(st.attrs["speed"], pwtest.EXAMPLE1_SPEED, places=12)
        self.assertAlmostEqual(st.attrs["period"], 0.30 / pwtest.EXAMPLE1_SPEED, places=9)
        with h5py.File(self.path, "r") as f:
            for name in ("t", "q", "qdot", "qddot", "torque", "foot", "reaction", "supporting"):
                np.testing.assert_array_equal(st[name].values, f[name][()], err_msg=name)
        self.assertEqual(st["torque"].dims, ("sample", "leg", "joint"))
        self.assertEqual(st["reaction"].dims, ("sample", "leg", "component"))
        self.assertEqual(list(st["leg"].values), list(range(1, 9)))
        self.assertEqual(list(st["joint_name"].values), ["hip", "knee"])
        np.testing.assert_allclose(st["phase"].values, np.arange(101) / 100, atol=1e-12)
        self.assertEqual(st["torque"].attrs["units"], "N m")
        p = pr.design_params(st)
        self.assertEqual(p["robot.l1"], 0.15)
        self.assertEqual(p["pipe.radius"], 0.375)
        self.assertEqual(p["drives.knee.max_speed"], 2.726)

    def test_geometry(self):
        """Hips (1.2), the knee from q (1.4), the foot from q equal to the stored foot, and the
        supporting feet on the wall: y_i = -h in the leg frame, distance rho from the axis."""
        st = self.step
        p = pr.design_params(st)
        l1, l2, d, rho = p["robot.l1"], p["robot.l2"], p["robot.d"], p["pipe.radius"]
        h = rho - d
        hips = pr.hip_positions(st)
        np.testing.assert_allclose(hips[:, 0], [0.4, 0.4, -0.4, -0.4] * 2)
        np.testing.assert_allclose(np.hypot(hips[:, 1], hips[:, 2]), d)
        q = st["q"].values
        x = l1 * np.sin(q[..., 0]) + l2 * np.sin(q[..., 0] - q[..., 1])
        y = -l1 * np.cos(q[..., 0]) - l2 * np.cos(q[..., 0] - q[..., 1])
        np.testing.assert_allclose(x, st["foot"].values[..., 0], atol=1e-9)
        np.testing.assert_allclose(y, st["foot"].values[..., 1], atol=1e-9)
        sup = st["supporting"].values.astype(bool)
        self.assertTrue(sup[:, :4].any() and sup[:, 4:].any())
        np.testing.assert_allclose(st["foot"].values[..., 1][sup], -h, atol=1e-12)
        pts = pr.leg_points(st)
        radial = np.hypot(pts["foot"][..., 1], pts["foot"][..., 2])
        np.testing.assert_allclose(radial[sup], rho, atol=1e-12)
        self.assertTrue((radial <= rho + 1e-12).all())  # no foot through the wall
        # legs 1-4 stay in the xy plane, 5-8 in xz
        np.testing.assert_allclose(pts["foot"][:, :4, 2], 0, atol=1e-15)
        np.testing.assert_allclose(pts["foot"][:, 4:, 1], 0, atol=1e-15)
        np.testing.assert_allclose(np.linalg.norm(pts["knee"] - hips[None], axis=-1), l1, atol=1e-12)
        np.testing.assert_allclose(np.linalg.norm(pts["foot"] - pts["knee"], axis=-1), l2, atol=1e-9)

    def test_open_any_step(self):
        st = pr.open_any_step(self.path)
        np.testing.assert_array_equal(st["q"].values, self.step["q"].values)
        with self.assertRaises(ValueError):
            pr.open_step(FILES["sweep"])


class OptimumTest(unittest.TestCase):
    """An optimize file (when the executable has `optimize`): /optimum and its step."""

    def test_open_optimum(self):
        exe = pwtest.executable()
        path = os.path.join(pwtest.RESULTS_DIR, "optimum.h5")
        pwtest.run([exe, "optimize", os.path.join(pwtest.SOURCE_DIR, "configs/paper/optimum.toml"), "-o", path,
                    "--force"])
        opt = pr.open_optimum(path)
        self.assertEqual(opt.attrs["variables"], ["robot.l2", "gait.s", "gait.x2"])
        self.assertEqual(opt.attrs["kind"], "optimize")
        for key in opt.attrs["variables"]:
            self.assertIn(f"point.{key}", opt.attrs)
        with h5py.File(path, "r") as f:
            np.testing.assert_array_equal(opt["end_V_exact"].values, f["optimum/end_V_exact"][()])
            self.assertEqual(opt.attrs["V_exact"], f["optimum"].attrs["V_exact"])
        self.assertEqual(np.nanmax(opt["end_V_exact"].values), opt.attrs["V_exact"])
        step = pr.open_step(path)  # the root of an optimize file: /optimum/step
        self.assertAlmostEqual(step.attrs["speed"], opt.attrs["V"], places=12)
        self.assertAlmostEqual(pr.design_params(step)["robot.l2"], opt.attrs["point.robot.l2"], places=12)
        pwtest.check_image(self, pp.save(pp.envelope(step), os.path.join(pwtest.OUT_DIR, "envelope_optimum.png")))


if __name__ == "__main__":
    unittest.main()
