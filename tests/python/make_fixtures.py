#!/usr/bin/python3
"""Fixture of the Python tests: real pipewalker output to plot.

  pipewalker sweep configs/paper/table2.toml -o R/t2.h5 --quiet --force --set output.trajectories="best"
  pipewalker simulate configs/paper/example1.toml --speed 0.079 -o R/step.h5 --force

R, the executable and the repository come from the environment (tests/python/CMakeLists.txt sets them):
PIPEWALKER_PY_RESULTS, PIPEWALKER_EXE, PIPEWALKER_SOURCE_DIR; see pwtest.py for the defaults.
"""
import sys

import pwtest

if __name__ == "__main__":
    paths = pwtest.make_fixtures(force=True)
    for name, path in paths.items():
        print(f"{name}: {path}")
    sys.exit(0)
