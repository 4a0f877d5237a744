#!/usr/bin/python3
"""scripts/notebooks/pipewalker_tour.ipynb runs from top to bottom without an error, on this
interpreter's kernel, against the fixture files."""
import json
import os
import sys
import tempfile
import unittest

import nbformat
from nbclient import NotebookClient

import pwtest


def setUpModule():
    global FILES
    FILES = pwtest.fixtures()


def kernel_for_this_python(tmp) -> str:
    """A kernel spec running sys.executable: the installed "python3" if it does, else one
    installed under `tmp` (JUPYTER_PATH points there)."""
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel
    try:
        spec = KernelSpecManager().get_kernel_spec("python3")
        if os.path.realpath(spec.argv[0]) == os.path.realpath(sys.executable):
            return "python3"
    except NoSuchKernel:
        pass
    from ipykernel.kernelspec import install
    install(kernel_name="pipewalker-python3", prefix=tmp, display_name="pipewalker /usr/bin/python3")
    os.environ["JUPYTER_PATH"] = os.path.join(tmp, "share", "jupyter") + os.pathsep + os.environ.get("JUPYTER_PATH", "")
    spec = KernelSpecManager().get_kernel_spec("pipewalker-python3")
    assert os.path.realpath(spec.argv[0]) == os.path.realpath(sys.executable), spec.argv
    return "pipewalker-python3"


class NotebookTest(unittest.TestCase):
    def test_runs(self):
        out = os.path.join(pwtest.OUT_DIR, "notebook")
        os.makedirs(out, exist_ok=True)
        with tempfile.TemporaryDirectory() as tmp:
            kernel = kernel_for_this_python(tmp)
            os.environ.update(PYDEVD_DISABLE_FILE_VALIDATION="1", PIPEWALKER_SWEEP=FILES["sweep"], PIPEWALKER_STEP=FILES["step"],
                              PIPEWALKER_NOTEBOOK_OUT=out, PIPEWALKER_NOTEBOOK_STRIDE="10")
            nb = nbformat.read(pwtest.NOTEBOOK, as_version=4)
            client = NotebookClient(nb, kernel_name=kernel, timeout=120,
                                    resources={"metadata": {"path": os.path.dirname(pwtest.NOTEBOOK)}})
            client.execute()  # raises CellExecutionError on the first failing cell
        nbformat.write(nb, os.path.join(out, "pipewalker_tour.executed.ipynb"))  # to look at
        outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
        self.assertFalse([o for o in outputs if o.output_type == "error"])
        pngs = [o for o in outputs if "image/png" in o.get("data", {})]
        self.assertGreaterEqual(len(pngs), 9)  # grid, best design: envelope, frame; heat map, best, envelope, reactions, envelope
        gifs = [o for o in outputs if "image/gif" in o.get("data", {})]
        self.assertEqual(len(gifs), 1)
        pwtest.check_image(self, os.path.join(out, "table2_heatmap.png"))
        self.assertGreater(pwtest.check_image(self, os.path.join(out, "example1_robot.gif"), kind="GIF")["n_frames"], 5)
        text = json.dumps([o.get("text", "") for o in outputs])
        self.assertIn("V = ", text)
        # the module's parts: a design in memory, a speed_many grid, scipy's refinement
        self.assertIn("speed_many: 3721 designs", text)
        self.assertIn("refined by scipy", text)
        import re
        m = re.search(r"V_exact = ([0-9.]+) m/s \(grid: ([0-9.]+)\)", text)
        self.assertIsNotNone(m, "no scipy result printed")
        self.assertGreaterEqual(float(m.group(1)), float(m.group(2)))  # refined, not worse
        # the notebook in the repository stays without outputs (nothing executed is committed)
        stored = nbformat.read(pwtest.NOTEBOOK, as_version=4)
        self.assertFalse([c for c in stored.cells if c.cell_type == "code" and c.get("outputs")])


if __name__ == "__main__":
    unittest.main()
