"""What issue 21 asks of the module: a Job pickles (to worker processes that lack its files), no
file in TMPDIR from any call, speed_many's margins, integer keys, Ctrl-C and thread limits,
sweep's shard and refusals, optimize without a file."""
import os
import pickle
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
import xarray as xr

from conftest import CONFIGS, cli

EXAMPLE1 = os.path.join(CONFIGS, "example1.toml")
POINTS_JOB = '[solver]\nsamples = 40\n[sweep]\npoints = "../data/designs.csv"\n'
CSV = "gait.s,gait.x2\n0.2,0.08\n0.3,0.1\n0.25,0.05\n"


def points_job(tmp_path):
    (tmp_path / "jobs").mkdir()
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "designs.csv").write_text(CSV)
    path = tmp_path / "jobs" / "points.toml"
    path.write_text(POINTS_JOB)
    return path


def test_job_pickles_to_the_same_job(pw):
    job = pw.Job(EXAMPLE1, set={"robot.l2": 0.2, "gait.x2": [0.1, 0.08, 0.06, 0.04]})
    back = pickle.loads(pickle.dumps(job))
    assert back._job.fingerprint() == job._job.fingerprint()
    assert (back.path, back.text, back.overrides) == (job.path, job.text, job.overrides)
    assert pw.speed(back)["V_exact"] == pw.speed(job)["V_exact"]
    assert back.with_set({"gait.s": 0.25})._job.fingerprint() == job.with_set({"gait.s": 0.25})._job.fingerprint()
    text = pw.Job(text='[gait]\ns = 0.2\n', set={"mass.m": 4.0})
    assert pickle.loads(pickle.dumps(text))._job.fingerprint() == text._job.fingerprint()


def test_job_with_a_points_csv_pickles_where_the_files_are_gone(pw, tmp_path):
    path = points_job(tmp_path)
    job = pw.Job(path)
    data = pickle.dumps(job)
    os.remove(tmp_path / "data" / "designs.csv")
    os.remove(path)  # a worker on another machine has neither
    back = pickle.loads(data)
    assert back._job.fingerprint() == job._job.fingerprint()
    assert back.path == str(path)  # the designs travel in the resolved job, not as a file
    out = pw.sweep(back, output=tmp_path / "points.h5")
    assert out.sizes["design"] == 3 and np.isfinite(out["V"].values).all()
    # the CSV changed on disk: the pickled job still has the designs it was made with
    (tmp_path / "data" / "designs.csv").write_text(CSV.replace("0.25", "0.26"))
    back = pickle.loads(data)
    assert back._job.fingerprint() == job._job.fingerprint()


def test_job_through_a_process_pool(pw):
    import multiprocessing as mp
    jobs = [pw.Job(EXAMPLE1, set={"gait.s": s}) for s in (0.2, 0.25, 0.3)]
    with mp.get_context("spawn").Pool(2) as pool:
        got = pool.map(pw.speed, jobs)
    assert [g["V_exact"] for g in got] == [pw.speed(j)["V_exact"] for j in jobs]


def test_no_file_left_in_tmpdir(pw, tmp_path):
    tmpdir = tmp_path / "tmp"
    tmpdir.mkdir()
    path = points_job(tmp_path)
    script = textwrap.dedent(f"""
        import os, pickle, numpy as np, pipewalker as pw
        job = pw.Job({str(EXAMPLE1)!r})
        for k in range(5):  # a new first design every call
            pw.speed_many(job, {{"gait.s": np.linspace(0.1 + 0.01 * k, 0.4, 10)}}, margins=k % 2 == 0)
        pw.simulate(job, speed=0.05)
        data = pickle.dumps(pw.Job({str(path)!r}))
        os.remove({str(tmp_path / "data" / "designs.csv")!r})
        pickle.loads(data)
        pw.optimize(pw.Job(text='[optimize]\\nvariables = [ {{ key = "gait.s", lower = 0.1, upper = 0.4 }} ]\\n'
                                'max_evaluations = 20\\n'))
    """)
    env = dict(os.environ, TMPDIR=str(tmpdir),
               PYTHONPATH=os.pathsep.join(os.path.abspath(p) for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p))
    subprocess.run([sys.executable, "-c", script], env=env, check=True, cwd=tmp_path)
    assert os.listdir(tmpdir) == []


def test_margins_are_the_cores(pw):
    job = pw.Job(EXAMPLE1)
    values = {"gait.s": np.array([0.3, 0.2, 0.6]), "gait.x2": np.array([0.08, 0.1, 0.3])}
    plain = pw.speed_many(job, values)
    ds = pw.speed_many(job, values, margins=True)
    np.testing.assert_array_equal(ds["V_exact"].values, plain["V_exact"].values)  # the same V
    assert ds["speed_margin"].dims == ("design", "leg", "joint") and ds["torque_margin"].attrs["units"] == "N m"
    for i in range(3):
        r = pw.speed(job.with_set({k: float(v[i]) for k, v in values.items()}))
        if r["margins"] is None:
            assert np.isnan(ds["speed_margin"].values[i]).all()
            continue
        for what in ("speed", "torque"):
            want = [[leg["hip"], leg["knee"]] for leg in r["margins"][what]["legs"]]
            np.testing.assert_array_equal(ds[f"{what}_margin"].values[i], want)
    assert ds["speed_margin"].sel(leg=1, joint="hip").size == 3


def test_integer_keys_vary(pw):
    """gait.gamma, gait.gamma[k] and solver.samples take whole numbers (once a float 1 was refused)."""
    job = pw.Job(EXAMPLE1)
    cases = [{"gait.gamma": [1, -1]}, {"gait.gamma[0]": [1, -1], "gait.gamma[2]": [-1, 1], "solver.samples": [100, 60]}]
    for values in cases:
        ds = pw.speed_many(job, values)
        for i in range(2):
            r = pw.speed(job.with_set({k: v[i] for k, v in values.items()}))
            got = ds["V_exact"].values[i]
            assert (np.isnan(got) if r["V_exact"] is None else r["V_exact"] == got), (values, i)
    with pytest.raises(ValueError, match=r"gait\.gamma\[design 0\] = 0\.5: must be \+1 or -1"):
        pw.speed_many(job, {"gait.gamma": [0.5]})


def test_thread_limits(pw, tmp_path):
    with pytest.raises(ValueError, match="from 1 to 4096"):
        pw.speed_many(pw.Job(), {"gait.s": [0.2]}, threads=100000)
    with pytest.raises(ValueError, match="from 1 to 4096"):
        pw.speed_many(pw.Job(), {"gait.s": [0.2]}, threads=-1)
    with pytest.raises(ValueError, match=r"-j: expected a number of threads from 1 to 4096 \(0: all cores\), got 1000000"):
        pw.sweep(pw.Job(os.path.join(CONFIGS, "table1.toml")), output=tmp_path / "t.h5", threads=10**6)
    assert not os.path.exists(tmp_path / "t.h5")


def test_sweep_refuses_an_empty_output_and_shards(pw, tmp_path):
    job = pw.Job(os.path.join(CONFIGS, "table2.toml"))
    for bad in ({"output": ""}, {"output": tmp_path / "x.h5", "shard": ""}):
        with pytest.raises(ValueError, match="expected a non-empty value, got an empty string"):
            pw.sweep(job, **bad)
    assert os.listdir(tmp_path) == []
    shards = [tmp_path / f"s{k}.h5" for k in (1, 2)]
    for k, out in enumerate(shards, 1):
        part = pw.sweep(job, output=out, shard=f"{k}/2")
        assert part.attrs["shard"] == f"{k}/2"
    cli("merge", tmp_path / "merged.h5", *shards)
    whole = pw.sweep(job, output=tmp_path / "whole.h5")
    with xr.open_dataset(tmp_path / "merged.h5", engine="h5netcdf") as merged:
        np.testing.assert_array_equal(merged["V"].values, whole["V"].values)
    assert "status_label" in whole  # pw.sweep gives pipewalker.results.open_sweep's Dataset


def test_optimize_without_a_file(pw, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    text = ('[gait]\ns = 0.12\nx2 = 0.15\n[optimize]\nmethod = "neldermead"\nvariables = [ { key = "robot.l2", '
            'lower = 0.13, upper = 0.25 }, { key = "gait.s", lower = 0.02, upper = 0.6 } ]\nstarts = [ [0.25, 0.12] ]\n'
            'max_evaluations = 60\n')
    ds = pw.optimize(pw.Job(text=text))
    assert ds.attrs["result"]["output"] is None and ds.attrs["result"]["V_exact"] > 0
    assert list(ds["variable"].values) == ["robot.l2", "gait.s"]
    job_file = tmp_path / "opt.toml"
    job_file.write_text(text)
    again = pw.optimize(pw.Job(job_file), output=False)
    assert again.attrs["result"]["V_exact"] == ds.attrs["result"]["V_exact"]
    assert sorted(os.listdir(tmp_path)) == ["opt.toml"]  # no results/ written
    # what the file would hold: the CLI's file opened by pipewalker.results, the same
    cli("optimize", job_file, "-o", tmp_path / "cli.h5")
    import pipewalker.results as pr
    ref = pr.open_optimum(tmp_path / "cli.h5")
    assert set(again.variables) == set(ref.variables) and set(again.coords) == set(ref.coords)
    for name in ref.variables:
        assert again[name].dims == ref[name].dims and again[name].dtype == ref[name].dtype, name
        np.testing.assert_array_equal(again[name].values, ref[name].values, err_msg=name)
        assert again[name].attrs == ref[name].attrs, name
        assert again[name].encoding.get("_FillValue") is ref[name].encoding.get("_FillValue") or \
            np.isnan(again[name].encoding["_FillValue"]) == np.isnan(ref[name].encoding["_FillValue"]), name
    timing = {"seconds", "result"}
    assert set(again.attrs) - timing == set(ref.attrs) - timing
    for k in set(ref.attrs) - timing:
        np.testing.assert_array_equal(again.attrs[k], ref.attrs[k], err_msg=k)


def test_ctrl_c_interrupts_speed_many(tmp_path):
    """SIGINT during a long speed_many: KeyboardInterrupt at the next block of 16 designs, long
    before the call would end."""
    script = textwrap.dedent("""
        import sys, time, numpy as np, pipewalker as pw
        print("start", flush=True)
        try:
            pw.speed_many(pw.Job(), {"gait.s": np.full(10**7, 0.3)}, threads=1)
        except KeyboardInterrupt:
            print("interrupted", time.monotonic(), flush=True)
            sys.exit(0)
        sys.exit(1)
    """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "start"
    time.sleep(1.0)  # well inside the 10^7 designs (minutes)
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 0, out
    stopped = float(out.split()[-1])
    # The whole call takes about a minute on one thread; stopping at the next block of 16 takes
    # milliseconds, but a loaded CI machine stretches the process's response (2.03 s seen once
    # with the bound at 2 s): any bound far below the call's length tells the two apart.
    assert stopped - sent < 10.0, stopped - sent
