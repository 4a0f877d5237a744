#!/usr/bin/python3
"""Every kind of file pipewalker writes, read by the five common readers: h5py, xarray with the
h5netcdf and the netcdf4 engines, netCDF4-python and ncdump (netCDF-C; NCO, CDO, MATLAB and R read
through the same library). Each reader runs in its own process (a crash is a failure, never the
test's end) and reports every string variable's values (the labels: joint, axis, component,
variable, parameter, ...) and every string attribute; all five must report the same, and the
global attributes title, history, source, references and Conventions must be there.

  PIPEWALKER_EXE=build/bin/pipewalker /usr/bin/python3 tests/python/test_readers.py
  /usr/bin/python3 tests/python/test_readers.py --read READER FILE   # one reader's report (JSON)
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

READERS = ("h5py", "h5netcdf", "xarray-netcdf4", "netCDF4", "ncdump")
# Attributes that are the storage's, not the data's: HDF5 dimension scales, netCDF-4 internals,
# and what xarray moves into `encoding` (coordinates, _FillValue) or decodes (_Encoding).
HIDDEN = {"DIMENSION_LIST", "REFERENCE_LIST", "CLASS", "NAME", "_Netcdf4Dimid", "_Netcdf4Coordinates",
          "_NCProperties", "coordinates", "_Encoding", "_FillValue"}
GLOBAL = ("Conventions", "title", "history", "source", "references")


def _text(v):
    return v.decode("utf-8") if isinstance(v, bytes) else str(v)


def _strings(values) -> list[str]:
    import numpy as np
    return [_text(x) for x in np.asarray(values, dtype=object).ravel().tolist()]


def _is_text(v) -> bool:
    import numpy as np
    if isinstance(v, (str, bytes)):
        return True
    return isinstance(v, np.ndarray) and v.dtype.kind in "OSU"


def _attrs(attrs) -> dict:
    out = {}
    for k, v in dict(attrs).items():
        if k in HIDDEN or not _is_text(v):
            continue
        s = _strings(v)
        out[k] = s[0] if len(s) == 1 else s
    return out


def read_h5py(path):
    import h5py
    report = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            where = "/" + name
            if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "OS":
                report[where] = _strings(obj.asstr()[()] if obj.dtype.kind == "O" else obj[()])
            report[where + "@"] = _attrs(obj.attrs)
        report["/@"] = _attrs(f.attrs)
        f.visititems(visit)
    return report


def _groups_h5py(path):
    import h5py
    out = ["/"]
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.append("/" + n) if isinstance(o, h5py.Group) else None)
    return out


def read_xarray(path, engine):
    import xarray as xr
    report = {}
    for g in _groups_h5py(path):
        with xr.open_dataset(path, engine=engine, group=None if g == "/" else g.strip("/")) as ds:
            base = "" if g == "/" else g
            report[(base or "/") + ("@" if base == "" else "@")] = _attrs(ds.attrs)
            for name, var in ds.variables.items():
                where = base + "/" + name
                if var.dtype.kind in "OSU":
                    report[where] = _strings(var.values)
                report[where + "@"] = _attrs(var.attrs)
    return report


def read_netcdf4(path):
    import netCDF4
    report = {}
    with netCDF4.Dataset(path) as nc:
        def walk(g, base):
            report[(base or "/") + "@"] = _attrs({k: g.getncattr(k) for k in g.ncattrs()})
            for name, var in g.variables.items():
                where = base + "/" + name
                var.set_auto_mask(False)
                if var.dtype == str or getattr(var.dtype, "kind", "") in "SU":
                    report[where] = _strings(var[...])
                report[where + "@"] = _attrs({k: var.getncattr(k) for k in var.ncattrs()})
            for name, sub in g.groups.items():
                walk(sub, base + "/" + name)
        walk(nc, "")
    return report


_CDL_STRING = re.compile(r'"((?:[^"\\]|\\.)*)"|\bNIL\b')


_CDL_ESCAPES = {"n": "\n", "t": "\t", "r": "\r", "b": "\b", "f": "\f", "v": "\v", "a": "\a", "0": "\0"}


def _cdl_unescape(s):
    return re.sub(r"\\(.)", lambda m: _CDL_ESCAPES.get(m.group(1), m.group(1)), s)


def _cdl_strings(text):
    # adjacent quoted pieces of one value are split by ncdump at newlines: "a\n", "b" stays two
    out = []
    for m in _CDL_STRING.finditer(text):
        out.append(None if m.group(0) == "NIL" else _cdl_unescape(m.group(1)))
    return out


def _cdl_name(name):
    return re.sub(r"\\(.)", r"\1", name or "")


def _cdl_statements(text):
    """(group path, section, statement) of CDL text; a statement ends with ';' outside quotes."""
    stack, section, stmt = [], None, ""
    for raw in text.splitlines():
        line = raw.strip()
        if not stmt:
            if line.startswith("netcdf ") or line.startswith("group: "):
                if line.startswith("group: "):
                    stack.append(line[len("group: "):].rstrip(" {"))
                yield "".join("/" + g for g in stack), "group", ""
                continue
            if line == "}" or line.startswith("} // group"):
                if stack:
                    stack.pop()
                continue
            if line in ("dimensions:", "variables:", "data:", "types:") or line.startswith("// "):
                section = line
                continue
            if not line:
                continue
        stmt = (stmt + "\n" + line) if stmt else line
        if re.search(r";\s*$", _CDL_STRING.sub("", line)) and _CDL_STRING.sub("", stmt).count('"') % 2 == 0:
            yield "".join("/" + g for g in stack), section, stmt
            stmt = ""


def read_ncdump(path):
    """ncdump's CDL, parsed: the header (`ncdump -h`: string attributes), then the data of the
    string variables (`ncdump -v /group/var,...`)."""
    header = subprocess.run(["ncdump", "-h", path], capture_output=True, text=True, check=True).stdout
    report, types = {}, {}
    for base, section, stmt in _cdl_statements(header):
        if section == "group":
            report.setdefault((base or "/") + "@", {})
            continue
        if section is None or not (section == "variables:" or section.startswith("// ")):
            continue
        attr = re.match(r'^(string\s+|char\s+)?([^\s:]*):(\S+)\s*=\s*(.*);$', stmt, re.S)
        if attr:
            kind, var, name, value = attr.groups()
            var, name = _cdl_name(var), _cdl_name(name)
            where = (base + "/" + var if var else (base or "/")) + "@"
            report.setdefault(where, {})
            if name in HIDDEN or not (kind or value.lstrip().startswith('"')):
                continue
            pieces = _cdl_strings(value)
            if kind == "string ":
                report[where][name] = pieces[0] if len(pieces) == 1 else pieces
            else:  # char: adjacent pieces are one text
                report[where][name] = "".join(x for x in pieces if x is not None)
            continue
        var = re.match(r"^(\S+)\s+((?:[^\s(\\]|\\.)+)\s*(\(.*\))?\s*;$", stmt)
        if var:
            types[base + "/" + _cdl_name(var.group(2))] = var.group(1)
            report.setdefault(base + "/" + _cdl_name(var.group(2)) + "@", {})
    wanted = [v for v, t in types.items() if t in ("string", "char")]
    if wanted:
        names = [w[1:] if w.count("/") == 1 else w for w in wanted]  # root variables by bare name
        data = subprocess.run(["ncdump", "-v", ",".join(names), path], capture_output=True, text=True,
                              check=True).stdout
        for base, section, stmt in _cdl_statements(data):
            m = re.match(r"^(\S+)\s*=\s*(.*);$", stmt, re.S)
            where = base + "/" + (_cdl_name(m.group(1)) if m else "")
            if section == "data:" and m and where in types:
                values = [v if v is not None else "<NIL>" for v in _cdl_strings(m.group(2))]
                report[where] = ["".join(values)] if types[where] == "char" else values
    return report


def read(reader, path):
    if reader == "h5py":
        return read_h5py(path)
    if reader == "h5netcdf":
        return read_xarray(path, "h5netcdf")
    if reader == "xarray-netcdf4":
        return read_xarray(path, "netcdf4")
    if reader == "netCDF4":
        return read_netcdf4(path)
    if reader == "ncdump":
        return read_ncdump(path)
    raise ValueError(reader)


def run_reader(reader, paths):
    """{path: (report or None, why)} of one reader in its own process over all `paths`; when that
    process fails (a crash ends it), each file again in a process of its own, to name the file."""
    def one_process(files):
        proc = subprocess.run([sys.executable, os.path.abspath(__file__), "--read", reader, *files],
                              capture_output=True, text=True, timeout=300)
        if proc.returncode != 0:
            tail = (proc.stderr.strip().splitlines() or [""])[-1]
            return None, f"exit {proc.returncode}" + (" (crashed)" if proc.returncode < 0 else "") + f": {tail[:160]}"
        return json.loads(proc.stdout), ""
    together, _ = one_process(paths)
    if together is not None:
        return {p: (together[p], "") for p in paths}
    out = {}
    for p in paths:
        rep, why = one_process([p])
        out[p] = (rep[p] if rep is not None else None, why)
    return out


# ---- the files -------------------------------------------------------------------------------

CHEAP = ('[gait]\ntau_ratio = 0.05\n[solver]\nsamples = 20\n')


def make_files(exe, source, tmp) -> dict:
    """One file of every kind: {kind: path}."""
    paper = os.path.join(source, "configs", "paper")

    def run(*args):
        subprocess.run([exe, *args], check=True, capture_output=True, text=True)

    def job(name, text):
        p = os.path.join(tmp, name)
        with open(p, "w") as f:
            f.write(text)
        return p

    files = {}
    files["sweep"] = os.path.join(tmp, "sweep.h5")
    run("sweep", os.path.join(paper, "table2.toml"), "-o", files["sweep"], "-q", "--set", 'output.trajectories="best"')
    files["sweep_large"] = os.path.join(tmp, "sweep_large.h5")  # 10^4 designs: its fields compressed
    run("sweep", job("large.toml", CHEAP + '[sweep]\naxes = [ { key = "gait.s", from = 0.02, to = 0.5, step = 0.0048 },\n'
                     '  { key = "gait.x2", from = -0.15, to = 0.18, step = 0.0033 } ]\n'), "-o", files["sweep_large"], "-q")
    files["sweep_all"] = os.path.join(tmp, "sweep_all.h5")
    run("sweep", job("all.toml", CHEAP + '[sweep]\naxes = [ { key = "gait.s", values = [0.1, 0.2, 0.3] },\n'
                     '  { key = "gait.x2[1]", values = [0.05, 0.08] } ]\n[output]\ntrajectories = "all"\n'),
        "-o", files["sweep_all"], "-q")
    files["sampled"] = os.path.join(tmp, "sampled.h5")
    run("sweep", job("sampled.toml", CHEAP + '[sweep]\nsampling = { method = "sobol", n = 16, seed = 3 }\n'
                     'axes = [ { key = "gait.s", lower = 0.05, upper = 0.4 }, { key = "robot.l2", lower = 0.13, '
                     'upper = 0.25 } ]\n[output]\ntrajectories = "best"\nbest = 3\n'), "-o", files["sampled"], "-q")
    with open(os.path.join(tmp, "designs.csv"), "w") as f:
        f.write("gait.s,gait.x2\n0.2,0.08\n0.3,0.1\n0.25,0.05\n")
    files["points"] = os.path.join(tmp, "points.h5")
    run("sweep", job("points.toml", CHEAP + '[sweep]\npoints = "designs.csv"\n'), "-o", files["points"], "-q")
    files["zip"] = os.path.join(tmp, "zip.h5")
    run("sweep", job("zip.toml", CHEAP + '[sweep]\naxes = [ { key = "gait.s", values = [0.2, 0.3] } ]\n'
                     'zip = [ { key = "robot.l1", values = [0.14, 0.15] }, { key = "robot.l2", values = [0.15, 0.16] } ]\n'),
        "-o", files["zip"], "-q")
    files["shard"] = os.path.join(tmp, "shard.h5")
    run("sweep", os.path.join(paper, "table1.toml"), "--shard", "1/2", "-o", files["shard"], "-q",
        "--set", 'output.trajectories="best"')
    files["step"] = os.path.join(tmp, "step.h5")
    run("simulate", os.path.join(paper, "example1.toml"), "--speed", "0.079", "-o", files["step"])
    files["optimum"] = os.path.join(tmp, "optimum.h5")
    run("optimize", job("opt.toml", '[gait]\nx2 = 0.15\ns = 0.12\n[optimize]\nmethod = "neldermead"\n'
                        'variables = [ { key = "robot.l2", lower = 0.13, upper = 0.25 }, '
                        '{ key = "gait.s", lower = 0.02, upper = 0.6 } ]\nstarts = [ [0.25, 0.12] ]\n'
                        'max_evaluations = 40\n'), "-o", files["optimum"])
    files["sensitivity"] = os.path.join(tmp, "sensitivity.h5")
    run("sensitivity", job("sens.toml", CHEAP + '[sensitivity]\nmethod = "morris"\nn = 4\nseed = 2\nbootstrap = 10\n'
                           'parameters = [ { key = "robot.l2", lower = 0.13, upper = 0.25 }, '
                           '{ key = "gait.s", lower = 0.06, upper = 0.48 } ]\n'), "-o", files["sensitivity"], "-q")
    return files


def _executable():
    exe = os.environ.get("PIPEWALKER_EXE")
    if exe:
        return exe
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.join(here, "..", "..", "build", "bin", "pipewalker")


class Fixture:
    tmp = files = reports = None


def setUpModule():
    Fixture.tmp = tempfile.TemporaryDirectory(prefix="pw_readers_")
    source = os.environ.get("PIPEWALKER_SOURCE_DIR") or os.path.join(os.path.dirname(__file__), "..", "..")
    Fixture.files = make_files(_executable(), source, Fixture.tmp.name)
    Fixture.reports = {}
    for r in READERS:
        got = run_reader(r, list(Fixture.files.values()))
        Fixture.reports.update({(kind, r): got[path] for kind, path in Fixture.files.items()})
    print(table(Fixture.files, Fixture.reports), file=sys.stderr)


def tearDownModule():
    Fixture.tmp.cleanup()


class Readers(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.files, cls.reports = Fixture.files, Fixture.reports

    def test_every_reader_reads_every_file(self):
        failed = {k: why for k, (rep, why) in self.reports.items() if rep is None}
        self.assertEqual(failed, {})

    def test_same_labels_and_attributes_everywhere(self):
        for kind in self.files:
            reference, _ = self.reports[(kind, "h5py")]
            self.assertIsNotNone(reference)
            for r in READERS[1:]:
                rep, _ = self.reports[(kind, r)]
                if rep is None:
                    continue  # counted by the test above
                with self.subTest(kind=kind, reader=r):
                    self.assertEqual(differences(reference, rep), [])

    def test_labels_are_the_words(self):
        rep, _ = self.reports[("step", "h5py")]
        self.assertEqual(rep["/joint"], ["hip", "knee"])
        self.assertEqual(rep["/axis"], ["x", "y"])
        self.assertEqual(rep["/component"], ["F", "N", "Phi"])
        rep, _ = self.reports[("optimum", "h5py")]
        self.assertEqual(rep["/optimum/variable"], ["robot.l2", "gait.s"])
        rep, _ = self.reports[("sensitivity", "h5py")]
        self.assertEqual(rep["/sensitivity/parameter"], ["robot.l2", "gait.s"])

    def test_global_attributes(self):
        for kind in self.files:
            rep, _ = self.reports[(kind, "netCDF4")]
            if rep is None:
                continue
            with self.subTest(kind=kind):
                attrs = rep["/@"]
                for name in GLOBAL:
                    self.assertIn(name, attrs)
                self.assertTrue(attrs["source"].startswith("pipewalker "), attrs["source"])
                self.assertIn("Bolotnik", attrs["references"])
                self.assertRegex(attrs["history"], r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ: .*pipewalker")


class FillValuesAndCompression(unittest.TestCase):
    """_FillValue NaN of the dataset's own type where NaN means "no value", as netCDF-C sees it;
    a large sweep's fields compressed (shuffle + deflate), a small one's not."""

    def test_fill_values(self):
        files = Fixture.files
        script = ("import json, sys, netCDF4\n"
                  "out = {}\n"
                  "for path, var in json.loads(sys.argv[1]):\n"
                  "    with netCDF4.Dataset(path) as nc:\n"
                  "        v = nc[var]\n"
                  "        f = v.getncattr('_FillValue') if '_FillValue' in v.ncattrs() else None\n"
                  "        out[path + ':' + var] = [str(v.dtype), None if f is None else type(f).__name__, repr(f)]\n"
                  "json.dump(out, sys.stdout)\n")
        wanted = [(files["sweep"], "V"), (files["sweep"], "V_exact"), (files["sweep"], "binding_phase"),
                  (files["sweep"], "trajectories/design_values"), (files["optimum"], "optimum/history_V_exact"),
                  (files["optimum"], "optimum/end_points"), (files["sensitivity"], "sensitivity/mu_star"),
                  (files["sweep"], "status")]
        proc = subprocess.run([sys.executable, "-c", script, json.dumps(wanted)], capture_output=True, text=True)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        got = json.loads(proc.stdout)
        for path, var in wanted[:-1]:
            self.assertEqual(got[f"{path}:{var}"], ["float64", "float64", "nan"], var)
        self.assertEqual(got[f"{files['sweep']}:status"][1], None)  # codes: every value is one

    def test_large_sweeps_compressed(self):
        import h5py
        with h5py.File(Fixture.files["sweep_large"], "r") as f:
            self.assertGreaterEqual(f["V"].size, 8192)
            for name in ("V", "V_exact", "status", "binding_phase", "feasible"):
                self.assertEqual((f[name].compression, f[name].shuffle, f[name].fletcher32), ("gzip", True, True), name)
            self.assertTrue(f["V"].id.get_storage_size() < f["V"].size * 8 / 2)
        with h5py.File(Fixture.files["sweep"], "r") as f:
            self.assertIsNone(f["V"].compression)  # 100 designs: one chunk, left as it is


def differences(a: dict, b: dict) -> list[str]:
    """What `b` reports differently from `a` (keys of either)."""
    out = []
    for k in sorted(set(a) | set(b)):
        if k not in b:
            out.append(f"{k}: missing")
        elif k not in a:
            out.append(f"{k}: extra {b[k]!r}"[:200])
        elif a[k] != b[k]:
            out.append(f"{k}: {a[k]!r} != {b[k]!r}"[:200])
    return out


def table(files, reports) -> str:
    """The kind x reader table: ok, the number of differences from h5py, or the failure."""
    lines = ["| file | " + " | ".join(READERS) + " |", "|---|" + "---|" * len(READERS)]
    for kind in files:
        ref, _ = reports[(kind, "h5py")]
        cells = []
        for r in READERS:
            rep, why = reports[(kind, r)]
            if rep is None:
                cells.append(why)
            elif r == "h5py" or not differences(ref, rep):
                cells.append("same")
            else:
                d = differences(ref, rep)
                cells.append(f"{len(d)} differ: {d[0][:90]}")
        lines.append(f"| {kind} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "--read":
        json.dump({path: read(sys.argv[2], path) for path in sys.argv[3:]}, sys.stdout)
        sys.exit(0)
    unittest.main()
