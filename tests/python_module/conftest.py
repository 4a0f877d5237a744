"""Shared set-up of the tests of the Python module `pipewalker` (tests/python_module/CMakeLists.txt runs
them with pytest under ctest). The module comes from PYTHONPATH (build/python), the executable
from PIPEWALKER_EXE; run by hand from the repository root:

    PYTHONPATH=build/python PIPEWALKER_EXE=build/bin/pipewalker /usr/bin/python3 -m pytest tests/python_module
"""
from __future__ import annotations

import json
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("PIPEWALKER_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
EXE = os.environ.get("PIPEWALKER_EXE") or os.path.join(SOURCE_DIR, "build", "bin", "pipewalker")
CONFIGS = os.path.join(SOURCE_DIR, "configs", "paper")
DATA = os.path.join(SOURCE_DIR, "tests", "data")

# Under ctest (PIPEWALKER_MIN_TESTS set) at least that many tests must run: a collection that
# finds nothing (pytest exit code 5) or loses a file fails instead of passing quietly.
MIN_TESTS = int(os.environ.get("PIPEWALKER_MIN_TESTS", "0"))


def pytest_collection_finish(session):
    if len(session.items) < MIN_TESTS:
        raise pytest.UsageError(f"only {len(session.items)} tests collected, expected at least {MIN_TESTS}")


def cli(*args, check=True):
    """Runs the executable; returns the CompletedProcess (text)."""
    proc = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"pipewalker {' '.join(map(str, args))} exited {proc.returncode}:\n{proc.stderr}")
    return proc


def cli_json(*args):
    return json.loads(cli(*args).stdout)


def cli_error(*args) -> str:
    """The message of a failing command (exit code 2), without the "pipewalker: error: " prefix."""
    proc = cli(*args, check=False)
    assert proc.returncode == 2, (proc.returncode, proc.stderr)
    line = proc.stderr.strip().splitlines()[-1]
    prefix = "pipewalker: error: "
    assert line.startswith(prefix), line
    return line[len(prefix):]


def set_args(values: dict) -> list[str]:
    """--set KEY=VALUE arguments for {key: value}, values as the module writes them."""
    import pipewalker as pw
    out = []
    for k, v in values.items():
        out += ["--set", f"{k}={pw._toml(v, k)}"]
    return out


def same_attrs(a: dict, b: dict) -> bool:
    """Attribute dicts equal, array values compared elementwise."""
    import numpy as np
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def strip_seconds(d: dict) -> dict:
    return {k: v for k, v in d.items() if k != "seconds"}


@pytest.fixture(scope="session")
def pw():
    import pipewalker
    return pipewalker
