#!/usr/bin/env python3
"""The layers of docs/ARCHITECTURE.md, held by the code: each folder includes only the folders
below it, the physics sees no TBB, HDF5 or I/O, and the sampling and sensitivity maths nothing
of the file layer. Usage: /usr/bin/python3 tests/docs/layers_test.py SOURCE_DIR"""
import pathlib
import re
import sys

# Which project folders each folder may include (itself always).
ALLOWED = {
    "core": set(),
    "job": {"core"},
    "expr": {"core", "job"},
    "optim": {"core", "job", "expr"},
    "io": {"core", "job", "expr"},
    "sweep": {"core", "job", "expr", "io", "optim"},
    "app": {"core", "job", "expr", "io", "optim", "sweep"},
    "cli": {"core", "job", "expr", "io", "optim", "sweep", "app"},
    "python": {"core", "job", "expr", "io", "optim", "sweep", "app"},
}
# System headers a folder must not include: the physics is pure computation.
FORBIDDEN_SYSTEM = {
    "core": re.compile(r"^(tbb/|hdf5|H5|toml\+\+|nlopt|CLI/|nlohmann/|pybind11|pagmo|muParser|fstream|iostream)"),
    "job": re.compile(r"^(tbb/|hdf5|H5|toml\+\+|nlopt|CLI/|pybind11|pagmo|muParser)"),
    "expr": re.compile(r"^(tbb/|hdf5|H5|toml\+\+|nlopt|CLI/|pybind11|pagmo)"),
}
# Files of sweep/ that are maths on samples and outputs: no file layer.
PURE_MATHS = re.compile(r"^sweep/(sampling|sensitivity|quantile_transform|uncertainty)\.(hpp|cpp)$")

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def problems(root: pathlib.Path):
    out = []
    for folder, allowed in ALLOWED.items():
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in (".hpp", ".cpp", ".h"):
                continue
            rel = path.relative_to(root).as_posix()
            text = path.read_text(encoding="utf-8", errors="replace")
            for kind, name in INCLUDE.findall(text):
                if kind == '"':
                    top = name.split("/", 1)[0]
                    if top in ALLOWED and top != folder and top not in allowed:
                        out.append(f"{rel}: includes {name} ({folder}/ may include {sorted(allowed) or 'nothing'} only)")
                    if PURE_MATHS.match(rel) and top == "io":
                        out.append(f"{rel}: includes {name} (the sampling and sensitivity maths include nothing of io/)")
                elif folder in FORBIDDEN_SYSTEM and FORBIDDEN_SYSTEM[folder].match(name):
                    out.append(f"{rel}: includes <{name}> ({folder}/ is pure computation)")
    return out


def self_test():
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        root = pathlib.Path(d)
        for f, text in {
            "core/a.cpp": '#include "core/b.hpp"\n#include <cmath>\n',
            "core/bad.cpp": '#include "io/hdf5.hpp"\n#include <tbb/parallel_for.h>\n',
            "job/ok.cpp": '#include "core/design.hpp"\n',
            "sweep/sampling.cpp": '#include "io/job.hpp"\n',
            "io/bad.cpp": '#include "sweep/run.hpp"\n',
        }.items():
            (root / f).parent.mkdir(parents=True, exist_ok=True)
            (root / f).write_text(text)
        found = problems(root)
        expect = ["core/bad.cpp: includes io/hdf5.hpp", "core/bad.cpp: includes <tbb/parallel_for.h>",
                  "io/bad.cpp: includes sweep/run.hpp", "sweep/sampling.cpp: includes io/job.hpp (the sampling"]
        for e in expect:
            assert any(p.startswith(e) for p in found), (e, found)
        assert not any(p.startswith("core/a.cpp") or p.startswith("job/ok.cpp") for p in found), found
    print("layers self-test: ok")


if __name__ == "__main__":
    if len(sys.argv) == 2 and sys.argv[1] == "--self-test":
        self_test()
        sys.exit(0)
    found = problems(pathlib.Path(sys.argv[1]))
    for p in found:
        print(p)
    print(f"{len(found)} layer problem(s)")
    sys.exit(1 if found else 0)
