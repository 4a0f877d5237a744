"""Shared set-up of the Python tests: where the executable, the repository and the fixture
files are. tests/python/CMakeLists.txt sets the environment; run by hand, the defaults are the
repository this file is in, its first build*/bin/pipewalker, and /tmp/pipewalker-python-tests
(fixtures are made there on first use)."""
from __future__ import annotations

import glob
import os
import subprocess
import sys

SOURCE_DIR = os.environ.get("PIPEWALKER_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
RESULTS_DIR = os.environ.get("PIPEWALKER_PY_RESULTS") or "/tmp/pipewalker-python-tests"
PLOT = [sys.executable, "-m", "pipewalker.plot"]  # the plots' command line (the package on PYTHONPATH)
NOTEBOOK = os.path.join(SOURCE_DIR, "scripts", "notebooks", "pipewalker_tour.ipynb")
SWEEP = os.path.join(RESULTS_DIR, "t2.h5")
STEP = os.path.join(RESULTS_DIR, "step.h5")
OUT_DIR = os.path.join(RESULTS_DIR, "out")   # plots the tests write (kept for a look)
EXAMPLE1_SPEED = 0.079


def cheap_sweep(axes: str, output: str = "") -> str:
    """A job of cheap designs (20-sample steps) over `axes` (the lines inside `axes = [ ... ]`),
    with `output` (an [output] table's lines) after it."""
    text = ("[gait]\ntau_ratio = 0.05   # 20 samples resolve the safety interval (solver.samples >= 1 / tau1)\n"
            "[solver]\nsamples = 20\n[sweep]\naxes = [\n" + axes + "]\n")
    return text + ("[output]\n" + output if output else "")


def executable() -> str:
    exe = os.environ.get("PIPEWALKER_EXE")
    if exe:
        return exe
    found = sorted(glob.glob(os.path.join(SOURCE_DIR, "build*", "bin", "pipewalker")), key=os.path.getmtime)
    if not found:
        raise RuntimeError("no pipewalker executable: set PIPEWALKER_EXE or build into build*/bin")
    return found[-1]


def run(cmd):
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode}:\n{proc.stdout}\n{proc.stderr}")
    return proc


def make_fixtures(force=False) -> dict:
    """Runs pipewalker for the fixture files unless they exist (or `force`)."""
    os.makedirs(RESULTS_DIR, exist_ok=True)
    exe = executable()
    if force or not os.path.exists(SWEEP):
        run([exe, "sweep", os.path.join(SOURCE_DIR, "configs/paper/table2.toml"), "-o", SWEEP, "--quiet",
             "--force", "--set", 'output.trajectories="best"'])
    if force or not os.path.exists(STEP):
        run([exe, "simulate", os.path.join(SOURCE_DIR, "configs/paper/example1.toml"), "--speed",
             str(EXAMPLE1_SPEED), "-o", STEP, "--force"])
    return {"sweep": SWEEP, "step": STEP}


def fixtures() -> dict:
    """The fixture files, made first if missing (running a test by hand)."""
    if not (os.path.exists(SWEEP) and os.path.exists(STEP)):
        make_fixtures()
    os.makedirs(OUT_DIR, exist_ok=True)
    return {"sweep": SWEEP, "step": STEP}


def list_first_stored(sweep_path) -> str:
    """The first stored trajectory of a sweep as KEY=VALUE,... (for pipewalker.plot --design)."""
    import pipewalker.results as pr
    step = pr.design_step(sweep_path)
    return ",".join(f"{k[len('axis.'):]}={v!r}" for k, v in step.attrs.items() if k.startswith("axis."))


def check_image(test, path, kind="PNG", min_size=(400, 300)):
    """Asserts `path` is a readable image of that format and at least min_size. Returns
    {"size", "n_frames", "info"}."""
    from PIL import Image
    test.assertTrue(os.path.isfile(path), f"{path} missing")
    test.assertGreater(os.path.getsize(path), 1000, path)
    with Image.open(path) as im:
        im.verify()  # structure check
    with Image.open(path) as im:
        test.assertEqual(im.format, kind, path)
        test.assertGreaterEqual(im.size[0], min_size[0], path)
        test.assertGreaterEqual(im.size[1], min_size[1], path)
        n_frames = getattr(im, "n_frames", 1)
        im.seek(n_frames - 1)  # decodes through every frame
        im.load()
        return {"size": im.size, "n_frames": n_frames, "info": dict(im.info)}


def image_frame(path, k):
    """Frame k of an image file as an RGB PIL image."""
    from PIL import Image
    with Image.open(path) as im:
        im.seek(k)
        return im.convert("RGB")
