#!/usr/bin/env bash
# A fresh clone of the repository (its committed HEAD): scripts/setup.sh lists the packages the
# module needs, the README's build (setup.sh's cmake line) makes build/python/pipewalker, and
# /usr/bin/python3 with PYTHONPATH=build/python imports it from there and computes Example 1.
# Only the module's target is built (the libraries it links), to keep CI short.
set -euo pipefail
src="$1"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
git clone -q "$src" "$tmp/clone"
cd "$tmp/clone"
for p in pybind11-dev python3-pybind11 python3-pytest python3-scipy python3-xarray python3-h5netcdf; do
  grep -q -- "$p" scripts/setup.sh || { echo "scripts/setup.sh does not install $p" >&2; exit 1; }
done
grep -q "PYTHONPATH=build/python" README.md || { echo "README.md does not say PYTHONPATH=build/python" >&2; exit 1; }
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2 --target pipewalker_python >/dev/null
test -f build/python/pipewalker/__init__.py
PYTHONPATH=build/python /usr/bin/python3 - "$tmp/clone" <<'PY'
import os, sys
import pipewalker as pw
clone = sys.argv[1]
assert os.path.realpath(pw.__file__).startswith(os.path.realpath(clone)), pw.__file__
r = pw.speed(pw.Job("configs/paper/example1.toml"))
assert r["V"] == 0.079, r
print("fresh clone: pipewalker", pw.__version__, "from", os.path.dirname(pw.__file__), "V =", r["V"])
PY
