#!/usr/bin/python3
"""pipewalker.results on a trajectories = "all" sweep (chunks of many designs, written by direct
chunk writes): design_step gives back exactly the stored arrays of the design asked for, from the
middle and the edges of HDF5 chunks, by index, multi-index and axis values; the float32 and LZ4
options read back (LZ4 through hdf5plugin)."""
import os
import tempfile
import unittest

import h5py
import numpy as np

import pwtest
import pipewalker.results as pr

JOB = pwtest.cheap_sweep("""  { key = "gait.s", from = 0.10, to = 0.40, step = 0.0075 },
  { key = "gait.x2", from = -0.15, to = 0.15, step = 0.0075 },
""", 'trajectories = "all"\n')
ARRAYS = ("t", "q", "qdot", "qddot", "torque", "foot", "reaction", "supporting")


class AllTrajectories(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        job = os.path.join(cls.tmp.name, "all.toml")
        with open(job, "w") as f:
            f.write(JOB)
        cls.paths = {}
        for name, sets in (("gzip", []), ("f32", ['output.precision="float32"']), ("lz4", ['output.compression="lz4"'])):
            out = os.path.join(cls.tmp.name, name + ".h5")
            cmd = [pwtest.executable(), "sweep", job, "-o", out, "--quiet"]
            for s in sets:
                cmd += ["--set", s]
            pwtest.run(cmd)
            cls.paths[name] = out

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_design_step_is_the_stored_row(self):
        path = self.paths["gzip"]
        with h5py.File(path) as f:
            g = f["trajectories"]
            stored = g["design"][()]
            self.assertGreater(stored.size, 300)
            self.assertEqual(g["q"].chunks[0], 256)  # many designs a chunk
            rows = [0, 1, 255, 256, stored.size // 2, stored.size - 1]
            expect = {r: {a: g[a][r] for a in ARRAYS} for r in rows}
            s_axis, x_axis = f["gait.s"][()], f["gait.x2"][()]
        for r in rows:
            index = int(stored[r])
            i, j = np.unravel_index(index, (s_axis.size, x_axis.size))
            for which in (index, (int(i), int(j)), {"gait.s": float(s_axis[i]), "gait.x2": float(x_axis[j])}):
                step = pr.design_step(path, which)
                self.assertEqual(step.attrs["index"], index)
                for a in ARRAYS:
                    got = step[a].values
                    self.assertEqual(got.dtype, expect[r][a].dtype, a)
                    self.assertTrue(np.array_equal(got.view(np.uint8), expect[r][a].view(np.uint8)), (r, a))
            self.assertEqual(step.attrs["speed"], step.attrs["V"])

    def test_float32_and_lz4_read_back(self):
        import hdf5plugin  # noqa: F401  (registers the LZ4 filter for h5py)
        with h5py.File(self.paths["gzip"]) as a, h5py.File(self.paths["f32"]) as b, h5py.File(self.paths["lz4"]) as c:
            for name in ARRAYS:
                x, y, z = a["trajectories/" + name][()], b["trajectories/" + name][()], c["trajectories/" + name][()]
                self.assertTrue(np.array_equal(x, z), name)
                if x.dtype == np.float64:
                    self.assertEqual(y.dtype, np.float32, name)
                    self.assertTrue(np.array_equal(y, x.astype(np.float32)), name)
        step = pr.design_step(self.paths["lz4"], int(h5py.File(self.paths["lz4"])["trajectories/design"][7]))
        self.assertEqual(step["q"].dtype, np.float64)


if __name__ == "__main__":
    unittest.main()
