"""pw.sensitivity and pw.uncertainty run the executable's studies in-process: the same files as
`pipewalker sensitivity` / `pipewalker uncertainty`, the figures of their --json as xarray, the
designs' samples beside them; bad input raises InputError with the executable's words."""
import json
import os

import numpy as np
import pytest

from conftest import EXE, SOURCE_DIR, cli, cli_json

STUDY = """
[uncertainty]
n = 1024
seed = 3
thresholds = [0.079]
parameters = [
  { key = "robot.l1", distribution = "normal", mean = 0.15, sd = 0.0005, truncate = 3 },
  { key = "robot.l2", distribution = "triangular", lower = 0.14, mode = 0.15, upper = 0.17 },
  { key = "env.mu", lower = 0.8, upper = 1.2 },
]
[sensitivity]
n = 256
bootstrap = 100
output = "V_exact"
"""


@pytest.fixture()
def job_file(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text(STUDY)
    return str(path)


def test_uncertainty_in_process_equals_the_cli(pw, job_file, tmp_path):
    ds = pw.uncertainty(pw.Job(job_file), output=tmp_path / "py.h5")
    ref = cli_json("uncertainty", job_file, "-o", tmp_path / "cli.h5", "--json", "-q")
    assert ds.attrs["output"] == ref["output"] == "V_exact"
    assert int(ds.attrs["evaluations"]) == ref["n"] == 1024
    stat = dict(zip(ds["statistic"].values.tolist(), ds["statistic_value"].values))
    assert stat["P_walk"] == ref["P_walk"]["value"]
    assert stat["mean"] == ref["mean"]["value"] and stat["std"] == ref["std"]["value"]
    for level, q in ref["quantiles"].items():
        assert float(ds.quantile_value.sel(quantile=float(level))) == q["value"]
        assert float(ds.quantile_lower.sel(quantile=float(level))) == q["interval"][0]
        assert float(ds.quantile_upper.sel(quantile=float(level))) == q["interval"][1]
    assert float(ds.exceedance.sel(threshold=0.079)) == ref["exceedance"]["0.079"]["value"]
    # The samples over `design` beside the estimates: the same file as the executable's.
    assert ds["robot.l1"].dims == ("design",) and ds.sizes["design"] == 1024
    cli_ds = pw.uncertainty(pw.Job(job_file), output=tmp_path / "cli.h5", resume=True)
    np.testing.assert_array_equal(ds["V_exact"].values, cli_ds["V_exact"].values)
    np.testing.assert_array_equal(ds["robot.l1"].values, cli_ds["robot.l1"].values)
    assert ds["robot.l1"].min() >= 0.1485 and ds["robot.l1"].max() <= 0.1515  # cut at 3 sd


def test_sensitivity_in_process_equals_the_cli(pw, job_file, tmp_path):
    ds = pw.sensitivity(pw.Job(job_file), output=tmp_path / "py.h5")
    ref = cli_json("sensitivity", job_file, "-o", tmp_path / "cli.h5", "--json", "-q")
    assert ds.attrs["output"] == "V_exact"
    for key, idx in ref["parameters"].items():
        for name in ("S1", "S1_conf", "ST", "ST_conf"):
            assert float(ds[name].sel(parameter=key)) == idx[name], (key, name)
    # The [sensitivity] without parameters took the [uncertainty] inputs, distributions and all.
    assert ref["parameters"]["robot.l1"]["distribution"] == "normal"
    assert "normal" in ds.attrs["distributions"]
    assert ds.sizes["design"] == 256 * 5


def test_studies_refuse_bad_input(pw, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('[uncertainty]\nparameters = [ { key = "env.mu", distribution = "normal", mean = 1, sd = 0 } ]\n')
    with pytest.raises(pw.InputError, match=r"bad.toml:2:.*\(env.mu\).sd: expected sd > 0"):
        pw.uncertainty(pw.Job(str(bad)), output=tmp_path / "x.h5")
    with pytest.raises(pw.InputError, match="no \\[sensitivity\\] table"):
        pw.sensitivity(pw.Job(text="[gait]\ns = 0.3\n"), output=tmp_path / "y.h5")
    assert not (tmp_path / "y.h5").exists()
