#!/usr/bin/python3
"""The robot picture and animation of a real step: a valid looping GIF, and the drawn robot
where the model puts it (hips (1.2), legs of lengths l1, l2, supporting feet on the wall)."""
import os
import shutil
import unittest

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402

import pwtest  # noqa: E402

import pipewalker.results as pr  # noqa: E402
import pipewalker.plot as pp  # noqa: E402
from pipewalker.plot import RobotDrawing  # noqa: E402


def setUpModule():
    global FILES, STEP
    FILES = pwtest.fixtures()
    STEP = pr.open_step(FILES["step"])


class AnimationTest(unittest.TestCase):
    def test_gif(self):
        path = pp.animate(STEP, os.path.join(pwtest.OUT_DIR, "robot.gif"), stride=3)
        im = pwtest.check_image(self, path, kind="GIF")
        self.assertEqual(im["n_frames"], len(range(0, 100, 3)))
        self.assertGreater(im["n_frames"], 10)
        self.assertEqual(im["info"].get("loop"), 0)  # loops forever
        self.assertGreater(im["info"].get("duration", 0), 0)
        frame = pwtest.image_frame(path, im["n_frames"] // 2)
        frame.save(os.path.join(pwtest.OUT_DIR, "robot_frame_mid.png"))
        self.assertGreater(len(set(frame.getdata())), 8)  # a picture, not a blank

    @unittest.skipIf(shutil.which("ffmpeg") is None, "no ffmpeg")
    def test_mp4(self):
        path = pp.animate(STEP, os.path.join(pwtest.OUT_DIR, "robot.mp4"), stride=10)
        with open(path, "rb") as fh:
            self.assertEqual(fh.read(12)[4:8], b"ftyp")

    def test_frame_png(self):
        fig = pp.robot_frame(STEP, 25)
        pwtest.check_image(self, pp.save(fig, os.path.join(pwtest.OUT_DIR, "robot_frame25.png")))

    def test_drawn_geometry(self):
        p = pr.design_params(STEP)
        a, b, d, rho = p["robot.a"], p["robot.b"], p["robot.d"], p["pipe.radius"]
        l1, l2 = p["robot.l1"], p["robot.l2"]
        drawing = RobotDrawing(STEP)
        sup = STEP["supporting"].values.astype(bool)
        hips_y = {0: (a, -d), 1: (a, d), 2: (b, -d), 3: (b, d), 4: (a, d), 5: (a, -d), 6: (b, d), 7: (b, -d)}
        for n in (0, 30, 60, 90):
            drawing.update(n)
            for coord in ("y", "z"):
                _, legs, lines, feet, _ = getattr(drawing, f"_{coord}")
                for i, line in zip(legs, lines):
                    x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
                    self.assertAlmostEqual(x[0], hips_y[i][0])
                    self.assertAlmostEqual(y[0], hips_y[i][1])
                    self.assertAlmostEqual(np.hypot(x[1] - x[0], y[1] - y[0]), l1, places=9)
                    self.assertAlmostEqual(np.hypot(x[2] - x[1], y[2] - y[1]), l2, places=7)
                    if sup[n, i]:
                        # on the wall: distance h = rho - d from the hip line, rho from the axis
                        self.assertAlmostEqual(abs(y[2] - y[0]), rho - d, places=9)
                        self.assertAlmostEqual(abs(y[2]), rho, places=9)
                    else:
                        self.assertLessEqual(abs(y[2]), rho + 1e-9)
            for i, line in enumerate(drawing._end_lines):
                yz = np.column_stack([line.get_xdata(), line.get_ydata()])
                self.assertAlmostEqual(np.hypot(*yz[0]), d)
                if sup[n, i]:
                    self.assertAlmostEqual(np.hypot(*yz[2]), rho, places=9)
        # the wall marks move backwards with the wall: -v t, periodic in s
        _, _, _, _, marks = drawing._y
        drawing.update(0)
        x0 = sorted(s[0][0] for s in marks.get_segments())
        drawing.update(10)
        x10 = sorted(s[0][0] for s in marks.get_segments())
        shift = (STEP.attrs["speed"] * STEP["t"].values[10]) % drawing.spacing
        self.assertAlmostEqual((x0[1] - x10[1]) % drawing.spacing, shift, places=9)


if __name__ == "__main__":
    unittest.main()
