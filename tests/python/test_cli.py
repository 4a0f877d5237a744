#!/usr/bin/python3
"""python3 -m pipewalker.plot end to end on real files."""
import os
import subprocess
import sys
import unittest

import pwtest


def setUpModule():
    global FILES
    FILES = pwtest.fixtures()


def plot(*args):
    return subprocess.run([*pwtest.PLOT, *args], capture_output=True, text=True)


class CliTest(unittest.TestCase):
    def test_help(self):
        proc = plot("--help")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        for cmd in ("heatmap", "best", "envelope", "reactions", "animate", "all"):
            self.assertIn(cmd, proc.stdout)
        proc = plot("animate", "--help")
        self.assertEqual(proc.returncode, 0)
        self.assertIn("--stride", proc.stdout)

    def test_all(self):
        out = os.path.join(pwtest.OUT_DIR, "all")
        proc = plot("all", FILES["sweep"], "--outdir", out, "--step", FILES["step"], "--stride", "20", "--dpi", "60")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        for name in ("heatmap.png", "best.png", "envelope.png", "reactions.png",
                     "best_design_envelope.png", "best_design_reactions.png"):
            pwtest.check_image(self, os.path.join(out, name))
            self.assertIn(os.path.join(out, name), proc.stdout)
        for name in ("robot.gif", "best_design_robot.gif"):
            im = pwtest.check_image(self, os.path.join(out, name), kind="GIF")
            self.assertEqual(im["n_frames"], len(range(0, 100, 20)))

    def test_single_commands(self):
        out = os.path.join(pwtest.OUT_DIR, "cli")
        first = pwtest.list_first_stored(FILES["sweep"])
        cases = [("heatmap", FILES["sweep"], "heatmap.png", ["--no-values"]),
                 ("envelope", FILES["sweep"], "envelope_sweep.png", ["--design", first])]
        for cmd, src, name, extra in cases:
            path = os.path.join(out, name)
            proc = plot(cmd, src, "-o", path, "--dpi", "60", *extra)
            self.assertEqual(proc.returncode, 0, f"{cmd}: {proc.stderr}")
            pwtest.check_image(self, path)
        path = os.path.join(out, "robot.gif")
        proc = plot("animate", FILES["step"], "-o", path, "--stride", "20", "--dpi", "50")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual(pwtest.check_image(self, path, kind="GIF")["n_frames"], 5)

    def test_errors(self):
        proc = plot("heatmap", os.path.join(pwtest.OUT_DIR, "no-such-file.h5"))
        self.assertEqual(proc.returncode, 2)
        self.assertIn("pipewalker.plot: error:", proc.stderr)
        proc = plot("heatmap", FILES["step"])  # not a sweep
        self.assertEqual(proc.returncode, 2)
        self.assertIn("not a sweep", proc.stderr)


if __name__ == "__main__":
    unittest.main()
