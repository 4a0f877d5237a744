#!/usr/bin/env bash
# The module in a fresh clone, after the README's setup:
#   - a fresh clone of SRC's committed HEAD holds the module's sources, its scripts/setup.sh installs
#     the packages the module needs, and its README says PYTHONPATH=build/python;
#   - the clone configures with the README's cmake line (pybind11 found, the module's target made);
#   - BUILD/python (the README's build of this tree: CI's is a fresh clone) imports with a clean
#     environment and PYTHONPATH=build/python, from a directory that is not the repository.
# With --full the clone is also built (the module's target) and imported: minutes on 2 cores.
#   tests/python_module/fresh_clone.sh SRC BUILD [--full]
set -euo pipefail
src="$1"
build="$2"
full="${3:-}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
git clone -q "$src" "$tmp/clone"
cd "$tmp/clone"
for f in python/CMakeLists.txt python/core_module.cpp python/pipewalker/__init__.py; do
  test -f "$f" || { echo "a fresh clone lacks $f (not committed?)" >&2; exit 1; }
done
for p in pybind11-dev python3-pybind11 python3-dev python3-pytest python3-scipy python3-xarray python3-h5netcdf; do
  grep -q -- "$p" scripts/setup.sh || { echo "scripts/setup.sh does not install $p" >&2; exit 1; }
done
grep -q "PYTHONPATH=build/python" README.md || { echo "README.md does not say PYTHONPATH=build/python" >&2; exit 1; }
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
grep -q "pipewalker_python" build/python/Makefile build/build.ninja 2>/dev/null ||
  { echo "the fresh clone's configure made no Python module target" >&2; exit 1; }
import_check='
import os, sys
import pipewalker as pw
where = os.path.realpath(os.path.dirname(pw.__file__))
assert where == os.path.realpath(sys.argv[1]), (where, sys.argv[1])
r = pw.speed(pw.Job(sys.argv[2]))
assert r["V"] == 0.079, r
print("pipewalker", pw.__version__, "from", where, ": Example 1 V =", r["V"])
'
if [ "$full" = "--full" ]; then
  cmake --build build -j2 --target pipewalker_python >/dev/null
  (cd "$tmp" && env -i PATH=/usr/bin:/bin HOME="$tmp" PYTHONPATH="$tmp/clone/build/python" /usr/bin/python3 -c "$import_check" \
     "$tmp/clone/build/python/pipewalker" "$tmp/clone/configs/paper/example1.toml")
fi
cd "$tmp"
env -i PATH=/usr/bin:/bin HOME="$tmp" PYTHONPATH="$build/python" /usr/bin/python3 -c "$import_check" \
  "$build/python/pipewalker" "$src/configs/paper/example1.toml"
