#!/usr/bin/env bash
# pipewalker as a new user installs it, outside the source tree:
#   1. `cmake --install BUILD --prefix P` into a temporary prefix; in a clean environment from a
#      directory outside the tree: bin/pipewalker gives Example 1's V = 0.079, sweeps the paper's
#      Tables 1-3 from the installed examples and the installed paper_tables.py finds every cell
#      as docs/MODEL.md says; the installed Python package imports (pipewalker, pipewalker.plot)
#      from P and draws a sweep with `python3 -m pipewalker.plot`; the man page lists every
#      command; the bash completion completes commands and options;
#   2. a project of its own configures with find_package(pipewalker CONFIG), builds against the
#      installed libraries and computes the same V;
#   3. `cpack -G DEB` makes a Debian package that declares its dependencies and, unpacked, runs
#      Example 1 and imports the package from its own files; its Python package lies where
#      Debian's /usr/bin/python3 finds it without PYTHONPATH (/usr/lib/python3/dist-packages).
#   tests/install/install_test.sh SOURCE BUILD
set -euo pipefail
src="$(cd "$1" && pwd)"
build="$(cd "$2" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install test: $*" >&2; exit 1; }
clean_env=(env -i PATH=/usr/bin:/bin HOME="$tmp" LANG=C.UTF-8 MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1)

# ---- 1. an installed prefix --------------------------------------------------------------------
prefix="$tmp/prefix"
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" || { cat "$tmp/install.log" >&2; fail "cmake --install failed"; }
exe="$prefix/bin/pipewalker"
examples="$prefix/share/doc/pipewalker/examples/paper"
for f in "$exe" "$prefix/share/man/man1/pipewalker.1.gz" "$prefix/share/bash-completion/completions/pipewalker" \
         "$prefix/share/doc/pipewalker/LICENSE" "$prefix/share/doc/pipewalker/CITATION.cff" \
         "$prefix/share/doc/pipewalker/HDF5_LAYOUT.md" "$prefix/lib/cmake/pipewalker/pipewalkerConfig.cmake" \
         "$prefix/include/pipewalker/core/speed_limit.hpp" "$examples/example1.toml" "$examples/reference/table2.csv"; do
  [ -e "$f" ] || fail "not installed: ${f#"$prefix"/}"
done
pydir="$(cd "$prefix" && ls -d lib/python3*/dist-packages)"
[ -f "$prefix/$pydir/pipewalker/__init__.py" ] || fail "the Python package is not in $pydir"

run="$tmp/run"  # outside the source tree
mkdir -p "$run"
cd "$run"
v="$("${clean_env[@]}" "$exe" speed "$examples/example1.toml" --json | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["V"])')"
[ "$v" = "0.079" ] || fail "installed pipewalker: Example 1 V = $v, expected 0.079"
# `pareto` loads pagmo2 through the module installed in LIBDIR/pipewalker (optim/pareto_loader.cpp)
cat >"$run/front.toml" <<'EOF'
[pareto]
objectives = [ { expr = "V_exact", sense = "maximize" }, { expr = "gait.s", sense = "minimize" } ]
variables = [ { key = "gait.s", lower = 0.02, upper = 0.60 } ]
population = 8
generations = 2
EOF
"${clean_env[@]}" "$exe" pareto "$run/front.toml" -o "$run/front.h5" --quiet >/dev/null ||
  fail "installed pipewalker: pareto does not run (its pagmo2 module not installed beside it?)"
for t in table1 table2 table3; do
  "${clean_env[@]}" "$exe" sweep "$examples/$t.toml" -o "$run/$t.h5" --quiet >/dev/null
done
"${clean_env[@]}" /usr/bin/python3 "$examples/paper_tables.py" "$run" >"$tmp/tables.txt" ||
  { cat "$tmp/tables.txt" >&2; fail "the installed tool does not give the paper's tables"; }

"${clean_env[@]}" PYTHONPATH="$prefix/$pydir" /usr/bin/python3 - "$prefix" "$examples/example1.toml" <<'EOF' ||
import os, sys
import pipewalker as pw, pipewalker.plot, pipewalker.results
where = os.path.realpath(pw.__file__)
assert where.startswith(os.path.realpath(sys.argv[1]) + os.sep), where
assert pw.speed(pw.Job(sys.argv[2]))["V"] == 0.079
assert pipewalker.results.open_sweep("table2.h5").sizes["gait.s"] == 10
front = pw.pareto(pw.Job("front.toml"), output="py_front.h5")
assert front.sizes["evaluation"] == 8 * 3, dict(front.sizes)  # generations 0, 1, 2
EOF
  fail "the installed Python package does not import or compute from $prefix/$pydir"
"${clean_env[@]}" PYTHONPATH="$prefix/$pydir" /usr/bin/python3 -m pipewalker.plot heatmap table2.h5 -o heatmap.png >/dev/null
[ -s heatmap.png ] || fail "python3 -m pipewalker.plot heatmap drew nothing"

for cmd in $("$exe" --help | sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && NF { print $1 }'); do
  zgrep -q "^\.SS $cmd\$" "$prefix/share/man/man1/pipewalker.1.gz" || fail "the man page lacks the command $cmd"
done
man -l "$prefix/share/man/man1/pipewalker.1.gz" 2>&1 >/dev/null | grep . && fail "man reports problems in pipewalker.1.gz"
complete_words() {  # the completion's candidates for the words given (the last one being completed)
  bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _pipewalker; echo "${COMPREPLY[*]}"' _ \
    "$prefix/share/bash-completion/completions/pipewalker" "$@"
}
[ "$(complete_words pipewalker swe)" = "sweep" ] || fail "completion of 'pipewalker swe': $(complete_words pipewalker swe)"
[ "$(complete_words pipewalker sweep job.toml --res)" = "--resume" ] || fail "completion of sweep --res"

# ---- 2. find_package(pipewalker) ---------------------------------------------------------------
installed_version="$("$exe" --version | awk '{print $2}')"  # e.g. 0.4.0: find_package asks for 0.4
cmake -S "$src/tests/install/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DPIPEWALKER_VERSION_WANTED="${installed_version%.*}" \
  >"$tmp/consumer.log" 2>&1 || { cat "$tmp/consumer.log" >&2; fail "find_package(pipewalker) does not configure"; }
cmake --build "$tmp/consumer" -j2 >>"$tmp/consumer.log" 2>&1 || { cat "$tmp/consumer.log" >&2; fail "the consumer does not build"; }
v="$("$tmp/consumer/consumer" "$examples/example1.toml")"
[ "$v" = "0.079" ] || fail "a project built on the installed libraries: V = $v"

# ---- 3. the Debian package ---------------------------------------------------------------------
(cd "$build" && cpack -G DEB -B "$tmp/deb" >"$tmp/cpack.log" 2>&1) || { cat "$tmp/cpack.log" >&2; fail "cpack -G DEB failed"; }
deb="$(ls "$tmp"/deb/pipewalker_*.deb)"
depends="$(dpkg-deb -f "$deb" Depends)"
for need in libtbb libhdf5 libnlopt python3-numpy python3-xarray python3-h5py python3-h5netcdf "python3 (>= 3"; do
  case "$depends" in *"$need"*) ;; *) fail "the .deb does not declare $need (Depends: $depends)" ;; esac
done
root="$tmp/root"
dpkg-deb -x "$deb" "$root"
/usr/bin/python3 -c 'import sys; assert "/usr/lib/python3/dist-packages" in sys.path' ||
  fail "Debian's python3 does not search /usr/lib/python3/dist-packages"
[ -f "$root/usr/lib/python3/dist-packages/pipewalker/__init__.py" ] ||
  fail "the .deb does not put the package in /usr/lib/python3/dist-packages (found without PYTHONPATH after dpkg -i)"
v="$("${clean_env[@]}" "$root/usr/bin/pipewalker" speed "$root/usr/share/doc/pipewalker/examples/paper/example1.toml" --json |
     /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["V"])')"
[ "$v" = "0.079" ] || fail "the unpacked .deb: Example 1 V = $v"
"${clean_env[@]}" "$root/usr/bin/pipewalker" pareto "$run/front.toml" -o "$tmp/deb_front.h5" --quiet >/dev/null ||
  fail "the unpacked .deb: pareto does not run"
"${clean_env[@]}" PYTHONPATH="$root/usr/lib/python3/dist-packages" /usr/bin/python3 -c '
import os, sys, pipewalker as pw, pipewalker.plot
assert os.path.realpath(pw.__file__).startswith(os.path.realpath(sys.argv[1])), pw.__file__
assert pw.speed(pw.Job(sys.argv[2]))["V"] == 0.079' "$root" "$root/usr/share/doc/pipewalker/examples/paper/example1.toml" ||
  fail "the unpacked .deb's Python package"
echo "install test: prefix, find_package(pipewalker) and the .deb ($(basename "$deb")) all give V = 0.079"
