#!/usr/bin/env bash
# Issue 22, item 15: a sweep's cost by design set at equal design counts, side by side for
# several pipewalker binaries in one run: a grid, a points CSV, a zipped grid and a sampled set
# of N designs each (trajectories "none", cheap designs: 20 samples), wall time and the summary
# line's writing and chunk-file seconds. Target: each set within 1.5x the grid's wall time.
#
#   bench/design_set_scale.sh [-n N] [-r REPEATS] [-k] BINARY [BINARY...]
#
# N defaults to 100000 (a 1000 x 100 grid; the points: N rows of a CSV; the zip: N/100 zipped
# values x 100; the sampled set: Sobol n = N). Each binary runs each set in turn, -r REPEATS
# times (alternating binaries, so a busy machine slows each alike). The CSV is parsed by the
# job reader (not the writer's cost): its "preparing" seconds are printed apart.
set -euo pipefail
n=100000
repeats=1
keep=0
usage="usage: $0 [-n N] [-r REPEATS] [-k] BINARY [BINARY...]"
while getopts "n:r:k" o; do
  case "$o" in
    n) n="$OPTARG" ;;
    r) repeats="$OPTARG" ;;
    k) keep=1 ;;
    *) echo "$usage" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || { echo "$usage" >&2; exit 2; }
work="$(mktemp -d "${TMPDIR:-/tmp}/pw-scale.XXXXXX")"
[ "$keep" = 1 ] || trap 'rm -rf "$work"' EXIT
rows=$((n / 100))
design='[gait]
tau_ratio = 0.05
[solver]
samples = 20
'
/usr/bin/python3 - "$work" "$n" "$rows" <<'EOF'
import sys
work, n, rows = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
with open(f"{work}/points.csv", "w") as f:
    f.write("gait.s,gait.x2\n")
    for i in range(n):
        f.write(f"{0.05 + 0.35 * ((i * 0.6180339887) % 1):.9f},{-0.15 + 0.3 * ((i * 0.4142135623) % 1):.9f}\n")
s = ", ".join(f"{0.05 + 0.35 * k / rows:.9f}" for k in range(rows))
x = ", ".join(f"{-0.15 + 0.3 * ((k * 0.4142135623) % 1):.9f}" for k in range(rows))
with open(f"{work}/zip.txt", "w") as f:
    f.write(f'zip = [ {{ key = "gait.s", values = [{s}] }}, {{ key = "gait.x2", values = [{x}] }} ]\n')
EOF
to_s=$(/usr/bin/python3 -c "print(f'{0.05 + ($rows - 1) * 0.0001:.4f}')")
printf '%s[sweep]\naxes = [ { key = "gait.s", from = 0.05, to = %s, step = 0.0001 }, { key = "gait.tau_ratio", from = 0.05, to = 0.0995, step = 0.0005 } ]\n' \
  "$design" "$to_s" > "$work/grid.toml"
printf '%s[sweep]\npoints = "points.csv"\n' "$design" > "$work/points.toml"
printf '%s[sweep]\naxes = [ { key = "gait.tau_ratio", from = 0.05, to = 0.0995, step = 0.0005 } ]\n%s' "$design" "$(cat "$work/zip.txt")" > "$work/zip.toml"
printf '%s[sweep]\nsampling = { method = "sobol", n = %s, seed = 7 }\naxes = [ { key = "gait.s", lower = 0.05, upper = 0.40 }, { key = "gait.x2", lower = -0.15, upper = 0.15 } ]\n' \
  "$design" "$n" > "$work/sampled.toml"
printf '%-10s %-40s %9s %9s %9s %9s %9s\n' set binary designs wall writing chunks preparing
for ((r = 0; r < repeats; ++r)); do
  for set in grid points zip sampled; do
    for b in "$@"; do
      out="$work/$set.h5"
      rm -rf "$out" "$out.chunks"
      line=$( { /usr/bin/time -f "WALL %e" "$b" sweep "$work/$set.toml" -o "$out" -j 2 --force >/dev/null; } 2>&1 || true)
      designs=$(echo "$line" | sed -n 's/^\([0-9]*\) designs in.*/\1/p' | head -1)
      wall=$(echo "$line" | sed -n 's/^WALL //p')
      writing=$(echo "$line" | sed -n 's/.*writing \([0-9.e+-]*\) s.*/\1/p' | head -1)
      chunks=$(echo "$line" | sed -n 's/.*chunk files \([0-9.e+-]*\) s.*/\1/p' | head -1)
      prep=$(echo "$line" | sed -n 's/.*preparing \([0-9.e+-]*\) s.*/\1/p' | head -1)
      printf '%-10s %-40s %9s %9s %9s %9s %9s\n' "$set" "$b" "${designs:-?}" "${wall:-?}" "${writing:-?}" "${chunks:-?}" "${prep:--}"
    done
  done
done
