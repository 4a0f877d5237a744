"""pw.keys() is `pipewalker keys`; pw.__version__ is `pipewalker --version`; pw.sweep and
pw.optimize run the executable's sweep and optimiser in-process and give the same files."""
import json
import os

import numpy as np
import pytest
import xarray as xr

from conftest import CONFIGS, cli, cli_json, same_attrs, strip_seconds


def test_version(pw):
    assert cli("--version").stdout.strip() == f"pipewalker {pw.__version__}"


def test_keys(pw):
    ref = cli_json("keys", "--json")
    assert pw.keys() == ref
    by_key = {k["key"]: k for k in ref}
    for key in ("robot.l2", "gait.x2", "gait.x2[3]", "solver.kappa", "gait.lift", "output.trajectories",
                "optimize.method", "sweep.axes", "sweep.sampling", "sweep.points", "sweep.zip",
                "sensitivity.method", "sensitivity.parameters"):
        assert key in by_key and by_key[key]["description"], key
    assert by_key["sensitivity.n"]["default"] == "1024" and by_key["sensitivity.output"]["default"] == '"V"'
    assert by_key["sensitivity.confidence"]["default"] == "0.95" and by_key["sensitivity.n"]["table"] == "sensitivity"
    assert by_key["robot.l2"]["unit"] == "m" and float(by_key["robot.l2"]["default"]) == pw.Job()["robot.l2"]
    assert by_key["drives.knee.max_speed"]["default"] == "2.726"
    assert by_key["solver.kappa"]["default"] == '"quarter"'
    # every numeric default reads back as the Job's value
    values = pw.Job().values()
    for k in ref:
        if k["numeric"] and k["default"] and not k["default"].startswith('"'):
            assert float(k["default"]) == values[k["key"]], k["key"]
    text = cli("keys").stdout
    assert all(k["key"] in text for k in ref)


def test_sweep_in_process_equals_the_cli(pw, tmp_path):
    job = os.path.join(CONFIGS, "table2.toml")
    cli("sweep", job, "-o", tmp_path / "cli.h5", "--quiet")
    ds = pw.sweep(pw.Job(job), output=tmp_path / "py.h5", threads=2)
    with xr.open_dataset(tmp_path / "cli.h5", engine="h5netcdf") as ref:
        for name in ref.data_vars:
            np.testing.assert_array_equal(ds[name].values, ref[name].values, err_msg=name)
            assert same_attrs(ds[name].attrs, ref[name].attrs), name
    assert ds.attrs["kind"] == "sweep" and ds.attrs["n_designs"] == 100
    with pytest.raises(ValueError, match="exists"):
        pw.sweep(pw.Job(job), output=tmp_path / "py.h5")
    again = pw.sweep(pw.Job(job), output=tmp_path / "py.h5", force=True, threads=1)
    np.testing.assert_array_equal(again["V"].values, ds["V"].values)


def test_optimize_in_process_equals_the_cli(pw, tmp_path):
    job = os.path.join(CONFIGS, "optimum.toml")
    sets = ["--set", "optimize.max_evaluations=300"]
    ref = cli_json("optimize", job, "-o", tmp_path / "cli.h5", "--json", *sets)
    ds = pw.optimize(pw.Job(job, set={"optimize.max_evaluations": 300}), output=tmp_path / "py.h5")
    mine = ds.attrs["result"]
    drop = lambda d: {k: v for k, v in strip_seconds(d).items() if k not in ("output", "starts")}  # noqa: E731
    assert drop(mine) == drop(ref)
    assert [strip_seconds(s) for s in mine["starts"]] == [strip_seconds(s) for s in ref["starts"]]
    with xr.open_dataset(tmp_path / "cli.h5", engine="h5netcdf", group="optimum") as opt:
        for name in opt.data_vars:
            np.testing.assert_array_equal(ds[name].values, opt[name].values, err_msg=name)
    assert ds.attrs["V_exact"] == ref["V_exact"]


def test_ctrl_c_stops_a_sweep_and_resume_finishes_it(pw, tmp_path):
    """SIGINT while pw.sweep computes (GIL released): KeyboardInterrupt naming the kept chunks;
    resume=True reuses them and gives the file an uninterrupted CLI run writes. The signal comes
    where the test says: the test hook sends it through the handlers once chunk 1 is written."""
    import subprocess
    import sys
    job = tmp_path / "big.toml"
    job.write_text('[sweep]\naxes = [ { key = "gait.s", from = 0.02, to = 0.46, step = 0.0005 },\n'
                   '  { key = "gait.x2", from = -0.15, to = 0.18, step = 0.001 } ]\n')  # 881 x 331
    out = tmp_path / "py.h5"
    script = (f"import pipewalker as pw\ntry:\n    pw.sweep(pw.Job({str(job)!r}), output={str(out)!r}, threads=1)\n"
              f"    print('FINISHED')\nexcept KeyboardInterrupt as e:\n    print('INTERRUPTED', e)\n")
    chunks = tmp_path / "py.h5.chunks"
    child = subprocess.run([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, timeout=300,
                           env={**os.environ, "PIPEWALKER_TEST_HOOK": "signal-after-chunk=1"})
    stdout = child.stdout
    assert child.returncode == 0, stdout
    assert "INTERRUPTED" in stdout and "resume=True" in stdout and str(chunks) in stdout, stdout
    assert not out.exists() and chunks.is_dir()
    ds = pw.sweep(pw.Job(job), output=out, resume=True, threads=2)
    assert not chunks.exists()
    cli("sweep", job, "-o", tmp_path / "cli.h5", "--quiet")
    with xr.open_dataset(tmp_path / "cli.h5", engine="h5netcdf") as ref:
        for name in ref.data_vars:
            np.testing.assert_array_equal(ds[name].values, ref[name].values, err_msg=name)
