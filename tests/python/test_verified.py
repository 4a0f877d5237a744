#!/usr/bin/python3
"""Verified data (issue 10, items 1 and 4): damaged chunk files are recomputed on --resume and the
result is identical to an uninterrupted run; damaged shards are refused by merge; a shard file
and a whole-sweep file are never taken for one another."""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import h5py
import numpy as np

import pwtest  # noqa: E402

EXE = pwtest.executable()
# About ten chunks of 2048 designs, a couple of seconds on two threads.
JOB = pwtest.cheap_sweep("""  { key = "robot.l2", from = 0.13, to = 0.25, step = 0.004 },
  { key = "gait.s", from = 0.02, to = 0.40, step = 0.01 },
  { key = "gait.x2", from = -0.15, to = 0.15, step = 0.02 },
""", 'trajectories = "best"\nbest = 3\n')
TIMING = {"created_utc", "history", "run_seconds", "compute_seconds", "write_seconds", "designs_per_second", "threads"}


def run(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True)


def datasets(path):
    """{name: (dtype, shape, bytes)} of every dataset, and the root attributes but timing."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                values = obj.asstr()[()] if h5py.check_string_dtype(obj.dtype) else obj[()]
                out[name] = (str(obj.dtype), obj.shape, repr(values.tolist()) if obj.dtype.kind == "O" else values.tobytes())
        f.visititems(visit)
        out["/attrs"] = {k: str(v) for k, v in f.attrs.items() if k not in TIMING}
    return out


def flip_chunk_bytes(path, name):
    """Flips bytes inside the stored data of dataset `name` (its first HDF5 chunk)."""
    with h5py.File(path, "r") as f:
        ds = f[name]
        offset = ds.id.get_offset()
        if offset is None:  # chunked (as every pipewalker dataset): the first chunk's bytes
            offset = ds.id.get_chunk_info(0).byte_offset
    with open(path, "r+b") as raw:
        raw.seek(offset + 8)
        b = raw.read(8)
        raw.seek(offset + 8)
        raw.write(bytes(x ^ 0x5A for x in b))


def rewrite_value(path, name, index, value):
    """Writes a value through HDF5 (the checksum stays valid): only the domain check sees it."""
    with h5py.File(path, "r+") as f:
        f[name][index] = value


def chunk_files(chunks):
    """The chunk files in `chunks` now; none once the run that made it has finished and removed it
    (it may go between any two looks)."""
    try:
        return [p for p in os.listdir(chunks) if p.startswith("chunk-")]
    except FileNotFoundError:
        return []


class Verified(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="pw_verified_")
        cls.job = os.path.join(cls.dir, "job.toml")
        with open(cls.job, "w") as f:
            f.write(JOB)
        cls.ref = os.path.join(cls.dir, "ref.h5")
        r = run("sweep", cls.job, "-o", cls.ref, "-q", "-j", "2")
        assert r.returncode == 0, r.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def interrupted(self, out):
        """A run stopped by SIGINT after its first two chunk files."""
        for attempt in range(5):
            for p in (out, out + ".chunks"):
                shutil.rmtree(p, ignore_errors=True) if os.path.isdir(p) else (os.path.exists(p) and os.remove(p))
            proc = subprocess.Popen([EXE, "sweep", self.job, "-o", out, "-q", "-j", "2"],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            t0 = time.time()
            second = os.path.join(out + ".chunks", "chunk-00000001.h5")
            while not os.path.exists(second) and time.time() - t0 < 30 and proc.poll() is None:
                time.sleep(0.005)
            proc.send_signal(signal.SIGINT)
            proc.wait()
            if proc.returncode != 0 and os.path.exists(second):
                return
        self.fail("could not interrupt a sweep after its first chunks")

    def test_range_axes_select_by_the_decimals_written(self):
        import xarray as xr
        with xr.open_dataset(self.ref, engine="h5netcdf") as ds:
            # robot.l2 from 0.13 by 0.004: 0.21 is point 20, stored as the double of 0.21
            v = ds.V.sel({"robot.l2": 0.21, "gait.s": 0.12, "gait.x2": 0.05})
            self.assertEqual(v.shape, ())
            self.assertEqual(float(ds["robot.l2"][20]), 0.21)
        r = run("report", self.ref, "--csv")
        self.assertIn("\n0.21,0.12,0.05,", r.stdout)

    def test_every_dataset_is_checksummed(self):
        for path in [self.ref]:
            with h5py.File(path, "r") as f:
                names = []
                # all but the labels: HDF5 cannot filter variable-length strings (checked by content instead)
                f.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) and not o.fletcher32
                             and h5py.check_string_dtype(o.dtype) is None else None)
                self.assertEqual(names, [], path)

    def test_resume_recomputes_damaged_chunks(self):
        for field, damage in [("V", "flip"), ("status", "flip"), ("status", "code"), ("V", "nan")]:
            with self.subTest(field=field, damage=damage):
                out = os.path.join(self.dir, f"r_{field}_{damage}.h5")
                self.interrupted(out)
                chunk = os.path.join(out + ".chunks", "chunk-00000000.h5")
                with h5py.File(chunk, "r") as f:
                    self.assertTrue(f[field].fletcher32)
                if damage == "flip":
                    flip_chunk_bytes(chunk, field)
                elif damage == "code":
                    rewrite_value(chunk, "status", 5, 7)  # not a flag value
                else:
                    # V = 99 (above solver.v_max) where the design is feasible
                    with h5py.File(chunk, "r") as f:
                        i = int(np.flatnonzero(f["feasible"][()] == 1)[0])
                    rewrite_value(chunk, "V", i, 99.0)
                r = run("sweep", self.job, "-o", out, "-q", "-j", "1", "--resume")
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertIn(chunk, r.stderr)
                self.assertIn("is damaged", r.stderr)
                self.assertIn("computing chunk 0 again", r.stderr)
                self.assertEqual(r.stderr.count("is damaged"), 1, r.stderr)
                self.assertEqual(datasets(out), datasets(self.ref))

    def test_kills_damage_and_resumes_end_in_the_uninterrupted_file(self):
        """kill -9 at random moments, bytes flipped in finished chunks between runs, and -j
        switching between 1 and 2 on every resume: the finished file equals the uninterrupted
        run's, dataset for dataset."""
        import random
        rng = random.Random(20261215)  # the same chaos on every run of the test
        out = os.path.join(self.dir, "chaos.h5")
        chunks = out + ".chunks"
        flipped = 0
        for attempt in range(12):
            args = ["sweep", self.job, "-o", out, "-q", "-j", str(1 + attempt % 2)]
            if attempt:
                args.append("--resume")
            proc = subprocess.Popen([EXE, *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            # Killed once 1-2 more chunk files than before exist (whatever the machine's speed),
            # a random fraction of a chunk's time later.
            have = len(chunk_files(chunks))
            target = have + rng.randint(1, 2)
            t0 = time.time()
            while proc.poll() is None and time.time() - t0 < 30:
                if len(chunk_files(chunks)) >= target:
                    break
                time.sleep(0.001)
            time.sleep(rng.uniform(0.0, 0.02))
            if proc.poll() is not None:  # finished before the kill
                break
            proc.send_signal(signal.SIGKILL)
            proc.wait()
            done = sorted(p for p in chunk_files(chunks) if p.endswith(".h5"))
            if done:  # damage a finished chunk: the next run must not use it
                flip_chunk_bytes(os.path.join(chunks, rng.choice(done)), rng.choice(["V", "status"]))
                flipped += 1
        r = run("sweep", self.job, "-o", out, "-q", "-j", "2", "--resume")
        if not os.path.exists(out) or r.returncode != 0:
            self.fail(f"the last resume did not finish: {r.returncode} {r.stderr}")
        self.assertGreater(flipped, 0, "no chunk was ever damaged: the test proved nothing")
        self.assertEqual(datasets(out), datasets(self.ref))
        self.assertFalse(os.path.exists(chunks))
        self.assertEqual([p for p in os.listdir(self.dir) if p.startswith("chaos.h5.part-")], [])

    def test_merge_refuses_a_damaged_shard(self):
        s1, s2 = (os.path.join(self.dir, f"s{k}.h5") for k in (1, 2))
        for k, s in ((1, s1), (2, s2)):
            r = run("sweep", self.job, "--shard", f"{k}/2", "-o", s, "-q", "--force")
            self.assertEqual(r.returncode, 0, r.stderr)
        merged = os.path.join(self.dir, "merged.h5")
        r = run("merge", merged, s1, s2, "--force")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(datasets(merged), datasets(self.ref))
        for field, damage in [("V", "flip"), ("status", "flip"), ("binding_condition", "code")]:
            with self.subTest(field=field, damage=damage):
                bad = os.path.join(self.dir, f"bad_{field}_{damage}.h5")
                shutil.copy(s1, bad)
                if damage == "flip":
                    flip_chunk_bytes(bad, field)
                else:
                    rewrite_value(bad, field, 3, 7)
                out = os.path.join(self.dir, f"m_{field}_{damage}.h5")
                r = run("merge", out, bad, s2)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertIn(bad, r.stderr)
                self.assertIn("damaged", r.stderr)
                self.assertFalse(os.path.exists(out))
                self.assertEqual([p for p in os.listdir(self.dir) if ".part-" in p], [])

    def test_shard_and_whole_are_not_taken_for_each_other(self):
        x = os.path.join(self.dir, "x.h5")
        r = run("sweep", self.job, "--shard", "1/2", "-o", x, "-q", "--force")
        self.assertEqual(r.returncode, 0, r.stderr)
        r = run("sweep", self.job, "-o", x, "-q", "--resume")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("shard 1/2", r.stderr)
        self.assertIn("not the whole sweep", r.stderr)
        y = os.path.join(self.dir, "y.h5")
        shutil.copy(self.ref, y)
        r = run("sweep", self.job, "--shard", "2/2", "-o", y, "-q", "--resume")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("the whole sweep", r.stderr)
        # report and optimize --from read only whole sweeps
        r = run("report", x)
        self.assertEqual(r.returncode, 2, r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
