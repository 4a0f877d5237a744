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


SMALL_SWEEP = """[sweep]
axes = [ { key = "robot.l2", values = [0.13, 0.15] }, { key = "gait.s", values = [0.2, 0.3] } ]
"""


@pytest.mark.parametrize("force", [False, True])
def test_sweep_refuses_its_job_file_as_output(pw, tmp_path, force):
    job = tmp_path / "j.toml"
    job.write_text(SMALL_SWEEP)
    args = ["sweep", job, "-o", job] + (["--force"] if force else [])
    expected = cli_error(*args)
    assert "job file" in expected
    with pytest.raises(ValueError) as info:
        pw.sweep(pw.Job(job), output=job, force=force)
    assert str(info.value) == expected
    assert isinstance(info.value, pw.InputError)
    assert job.read_text() == SMALL_SWEEP
    assert not (tmp_path / "j.toml.chunks").exists()


@pytest.mark.parametrize("name", ["sub", "sub/", "new/"])
def test_sweep_refuses_a_directory_as_output(pw, tmp_path, name):
    job = tmp_path / "j.toml"
    job.write_text(SMALL_SWEEP)
    (tmp_path / "sub").mkdir()
    output = str(tmp_path / name) + ("/" if name.endswith("/") else "")
    expected = cli_error("sweep", job, "-o", output)
    assert f"'{output}'" in expected
    with pytest.raises(ValueError) as info:
        pw.sweep(pw.Job(job), output=output)
    assert str(info.value) == expected
    assert sorted(p.name for p in tmp_path.iterdir()) == ["j.toml", "sub"]
    assert list((tmp_path / "sub").iterdir()) == []
