"""Bad input raises ValueError (pw.InputError) with the executable's words."""
import os

import pytest

from conftest import CONFIGS, cli_error

EXAMPLE1 = os.path.join(CONFIGS, "example1.toml")


@pytest.mark.parametrize("values, arg", [
    ({"robot.l2": -0.1}, "robot.l2=-0.1"),
    ({"robot.nope": 1.0}, "robot.nope=1.0"),
    ({"gait.gamma": 2}, "gait.gamma=2"),
    ({"gait.x2": [0.1, 0.2]}, "gait.x2=[0.1, 0.2]"),
    ({"solver.kappa": "half"}, 'solver.kappa="half"'),
    ({"gait.tau_ratio": 0.3}, "gait.tau_ratio=0.3"),
])
def test_set_errors(pw, values, arg):
    expected = cli_error("speed", EXAMPLE1, "--set", arg)
    with pytest.raises(ValueError) as info:
        pw.Job(EXAMPLE1, set=values)
    assert str(info.value) == expected
    assert isinstance(info.value, pw.InputError)
    assert next(iter(values)) in str(info.value)


def test_missing_and_malformed_files(pw, tmp_path):
    missing = str(tmp_path / "nope.toml")
    with pytest.raises(ValueError) as info:
        pw.Job(missing)
    assert str(info.value) == cli_error("speed", missing)
    bad = tmp_path / "bad.toml"
    bad.write_text("[robot]\nl2 = \n")
    with pytest.raises(ValueError) as info:
        pw.Job(bad)
    assert str(info.value) == cli_error("speed", bad)
    assert str(bad) in str(info.value)


def test_bad_speed(pw):
    with pytest.raises(ValueError) as info:
        pw.simulate(pw.Job(EXAMPLE1), speed=-1.0)
    assert str(info.value) == cli_error("simulate", EXAMPLE1, "--speed", "-1", "-o", "/nonexistent/x.h5")


def test_sweep_without_axes(pw, tmp_path):
    with pytest.raises(ValueError) as info:
        pw.sweep(pw.Job(EXAMPLE1), output=tmp_path / "x.h5")
    assert str(info.value) == cli_error("sweep", EXAMPLE1, "-o", tmp_path / "x.h5")
    assert not (tmp_path / "x.h5").exists()
