#!/usr/bin/env bash
# A trajectories = "all" sweep killed with SIGKILL and resumed gives the uninterrupted file:
# every dataset identical. Also prints the runs' wall time and peak memory.
#
#   bench/resume_check.sh [-n SIDE] [-f FRACTION] BINARY
#
# SIDE x SIDE designs (default 317: 100,489), the first run killed after FRACTION (default 0.5)
# of the reference run's time, then resumed (--resume) to the end.
set -euo pipefail
side=317
frac=0.5
while getopts "n:f:" o; do
  case "$o" in
    n) side="$OPTARG" ;;
    f) frac="$OPTARG" ;;
    *) echo "usage: $0 [-n SIDE] [-f FRACTION] BINARY" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
(($# == 1)) && [ -x "$1" ] || { echo "usage: $0 [-n SIDE] [-f FRACTION] BINARY" >&2; exit 2; }
bin="$1"
work="$(mktemp -d "${TMPDIR:-/tmp}/pw_resume_check.XXXXXX")"
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$side" "$work/job.toml" <<'PY'
import sys
n, path = int(sys.argv[1]), sys.argv[2]
s = ", ".join(repr(round(0.10 + 0.30 * i / (n - 1), 12)) for i in range(n))
x = ", ".join(repr(round(-0.15 + 0.30 * i / (n - 1), 12)) for i in range(n))
open(path, "w").write(f'[sweep]\naxes = [\n  {{ key = "gait.s", values = [{s}] }},\n'
                      f'  {{ key = "gait.x2", values = [{x}] }},\n]\n[output]\ntrajectories = "all"\n')
PY
echo "trajectories = \"all\", $((side * side)) designs: reference run"
/usr/bin/time -f "  wall %e s, peak RSS %M kB" "$bin" sweep "$work/job.toml" -o "$work/ref.h5" -q >/dev/null
ref_s=$(/usr/bin/python3 -c "import h5py; print(h5py.File('$work/ref.h5')['/'].attrs['run_seconds'])")
kill_after=$(/usr/bin/python3 -c "print(round($ref_s * $frac, 2))")
echo "killed run: SIGKILL after $kill_after s"
"$bin" sweep "$work/job.toml" -o "$work/k.h5" -q >/dev/null 2>&1 &
pid=$!
sleep "$kill_after"
kill -KILL "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
echo "  chunk files left: $(ls "$work/k.h5.chunks" 2>/dev/null | grep -c '^chunk-' || true), output exists: $([ -e "$work/k.h5" ] && echo yes || echo no)"
echo "resumed run"
/usr/bin/time -f "  wall %e s, peak RSS %M kB" "$bin" sweep "$work/job.toml" -o "$work/k.h5" --resume 2>&1 >/dev/null | grep -v "^sweep:" || true
/usr/bin/python3 - "$work/ref.h5" "$work/k.h5" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
names = []
a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
other = []
b.visititems(lambda n, o: other.append(n) if isinstance(o, h5py.Dataset) else None)
assert sorted(names) == sorted(other), "different datasets"
def same(x, y):  # bit for bit; words (variable-length strings) as the words
    if x.dtype == object or y.dtype == object:
        return x.dtype == y.dtype and x.shape == y.shape and x.tolist() == y.tolist()
    return np.array_equal(np.ascontiguousarray(x).view(np.uint8), np.ascontiguousarray(y).view(np.uint8))
bad = [n for n in names if a[n].dtype != b[n].dtype or a[n].shape != b[n].shape or not same(a[n][()], b[n][()])]
k = a["trajectories/design"].shape[0] if "trajectories" in a else 0
print(f"{len(names)} datasets, {k} stored trajectories: " + ("identical" if not bad else f"DIFFERENT: {bad}"))
sys.exit(1 if bad else 0)
PY
