#!/usr/bin/python3
"""Write errors (issue 10, item 7): on a full disk every writer prints one line naming the path and
the OS's reason, exits 1 (no crash, no HDF5 diagnostic), leaves no partial file, and commits no
chunk file whose close failed. Needs a small tmpfs (mount -t tmpfs -o size=1m): skipped with a
message where mounting is impossible, never under CI=true."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import h5py

import pwtest  # noqa: E402

EXE = pwtest.executable()
PAPER = os.path.join(pwtest.SOURCE_DIR, "configs", "paper")
JOB = pwtest.cheap_sweep("""  { key = "robot.l2", from = 0.13, to = 0.25, step = 0.002 },
  { key = "gait.s", from = 0.02, to = 0.40, step = 0.01 },
  { key = "gait.x2", from = -0.15, to = 0.15, step = 0.01 },
""")


def run(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True)


class WriteErrors(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.mkdtemp(prefix="pw_write_errors_")
        cls.full = os.path.join(cls.work, "full")
        os.mkdir(cls.full)
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", cls.full], capture_output=True, text=True)
        cls.mounted = r.returncode == 0
        cls.why = (r.stderr or r.stdout).strip()
        cls.job = os.path.join(cls.work, "job.toml")
        with open(cls.job, "w") as f:
            f.write(JOB)

    @classmethod
    def tearDownClass(cls):
        if cls.mounted:
            subprocess.run(["umount", cls.full])
        shutil.rmtree(cls.work, ignore_errors=True)

    def setUp(self):
        if not self.mounted:
            if os.environ.get("CI") == "true":
                self.fail(f"cannot mount a tmpfs under CI=true: {self.why}")
            self.skipTest(f"cannot mount a small tmpfs here ({self.why}): full-disk tests skipped")
        for name in os.listdir(self.full):
            p = os.path.join(self.full, name)
            shutil.rmtree(p) if os.path.isdir(p) else os.remove(p)

    def fill(self, leave_kib):
        """Fills the tmpfs but `leave_kib` KiB."""
        free = shutil.disk_usage(self.full).free // 1024
        with open(os.path.join(self.full, "filler"), "wb") as f:
            f.write(b"\0" * max(0, (free - leave_kib) * 1024))

    def expect_one_line_failure(self, r, path):
        self.assertEqual(r.returncode, 1, r.stderr)  # not 139 (a crash), not 0
        lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
        self.assertEqual(len(lines), 1, r.stderr)
        self.assertIn(path, lines[0])
        self.assertIn("No space left on device", lines[0])
        self.assertNotIn("HDF5-DIAG", r.stderr)
        left = [n for n in os.listdir(self.full) + os.listdir(os.path.dirname(path))
                if ".part-" in n or n.endswith(".tmp")]
        self.assertEqual(left, [], "partial files left")

    def test_simulate(self):
        self.fill(40)
        out = os.path.join(self.full, "step.h5")
        r = run("simulate", os.path.join(PAPER, "table2.toml"), "--speed", "0.05", "-o", out)
        self.expect_one_line_failure(r, out)
        self.assertFalse(os.path.exists(out))

    def test_sweep_keeps_only_complete_chunks(self):
        out = os.path.join(self.full, "sweep.h5")
        r = run("sweep", self.job, "-o", out, "-q", "-j", "2")
        chunks = out + ".chunks"
        self.expect_one_line_failure(r, chunks)
        self.assertFalse(os.path.exists(out))
        # Every chunk file under its final name is complete and reads back (checksums verified);
        # no chunk whose close failed was renamed into place.
        names = sorted(n for n in os.listdir(chunks) if n.startswith("chunk-"))
        self.assertTrue(names, os.listdir(chunks))
        for n in names:
            with h5py.File(os.path.join(chunks, n), "r") as f:
                self.assertEqual(f.attrs["complete"], "yes")
                for d in ("V", "status", "design"):
                    f[d][()]
        self.assertNotIn(f"chunk-{len(names):08d}.h5", os.listdir(chunks))

    def test_merge(self):
        shards = []
        for k in (1, 2):
            s = os.path.join(self.work, f"s{k}.h5")
            r = run("sweep", self.job, "--shard", f"{k}/2", "-o", s, "-q", "--force")
            self.assertEqual(r.returncode, 0, r.stderr)
            shards.append(s)
        out = os.path.join(self.full, "merged.h5")
        self.fill(64)  # the merged fields are compressed: less than the tmpfs would hold
        r = run("merge", out, *shards)
        self.expect_one_line_failure(r, out)
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main(verbosity=2)
