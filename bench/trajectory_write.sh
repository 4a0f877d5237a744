#!/usr/bin/env bash
# A trajectories = "all" sweep, side by side for several pipewalker binaries in one run:
# compute time, write time, MB/s of file data, designs/s, peak memory, and the time to read one
# design's trajectory back with pipewalker.results.
#
#   bench/trajectory_write.sh [-n SIDE] [-s K/N] [-r REPEATS] [-k] BINARY [BINARY...]
#
# The grid is SIDE x SIDE designs (gait.s x gait.x2; default 201: 40,401 designs, about half of
# them with a step). Each binary runs the same job once, in turn, into a scratch directory
# (removed at the end unless -k); -r REPEATS runs the whole list that many times (alternating
# the binaries, so that a busy machine slows each alike). -s K/N: shard K of N of the sweep
# (`sweep --shard K/N`: a shard file; "read 1" is left out). Figures per binary:
#   wall        the run's elapsed time (/usr/bin/time), s
#   compute     the file's compute_seconds (evaluation time summed over chunks), s
#   compress    trajectory compression in the worker threads, s (the summary line's "compressed
#               by the workers"; 0 where the binary compresses in its writer, inside `write`)
#   write       the file's write_seconds (time the run spent on writing beyond computing and
#               compressing in the workers), s
#   file        the output's size, MB (10^6 bytes)
#   MB/s        file / write: the writer's rate of file data
#   MB/s run    file / wall
#   designs/s   designs / wall (end to end)
#   RSS         peak resident memory (/usr/bin/time), MB
#   e2e/comp    compress / wall: the share of the run spent in the workers' compression phase
#               (its wall time, which other threads on the same cores stretch)
#   e2e/cpu     (compression's CPU time / threads) / wall: the end-to-end rate of file data against
#               what compressing it alone on the same cores allows (issue 22, item 18's target:
#               >= 0.8); "-" for a binary that does not report that CPU time
#   read 1      seconds for pipewalker.results.design_step(file, <a stored design>) (fresh process)
#   alone       compressing the output's trajectories alone on the run's threads, best of 3, s
#               (build/bin/compress_alone: every chunk through its dataset's pipeline, nothing
#               else; the same code whichever binary wrote the file)
#   e2e/alone   alone / wall: the run's rate of file data against compression alone on the same
#               cores, measured side by side (issue 22, item 18's target: >= 0.8)
# With -r 2 or more, a last table: per binary, the median wall and alone of its runs and their ratio.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
side=201
keep=0
shard=""
repeats=1
usage="usage: $0 [-n SIDE] [-s K/N] [-r REPEATS] [-k] BINARY [BINARY...]"
while getopts "n:s:r:k" o; do
  case "$o" in
    n) side="$OPTARG" ;;
    s) shard="$OPTARG" ;;
    r) repeats="$OPTARG" ;;
    k) keep=1 ;;
    *) echo "$usage" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
(($# >= 1)) || { echo "$usage" >&2; exit 2; }
[[ "$side" =~ ^[0-9]+$ ]] && ((side >= 2)) || { echo "$0: -n SIDE must be an integer >= 2" >&2; exit 2; }
[[ "$repeats" =~ ^[0-9]+$ ]] && ((repeats >= 1)) || { echo "$0: -r REPEATS must be an integer >= 1" >&2; exit 2; }
[ -z "$shard" ] || [[ "$shard" =~ ^[0-9]+/[0-9]+$ ]] || { echo "$0: -s K/N expected, got '$shard'" >&2; exit 2; }
for b in "$@"; do [ -x "$b" ] || { echo "$0: '$b' is not an executable" >&2; exit 2; }; done

work="$(mktemp -d "${TMPDIR:-/tmp}/pw_traj_bench.XXXXXX")"
((keep)) || trap 'rm -rf "$work"' EXIT
# gait.s in [0.10, 0.40] and gait.x2 in [-0.15, 0.15], SIDE evenly spaced values each.
/usr/bin/python3 - "$side" "$work/job.toml" <<'EOF'
import sys
n, path = int(sys.argv[1]), sys.argv[2]
s = ", ".join(repr(round(0.10 + 0.30 * i / (n - 1), 12)) for i in range(n))
x = ", ".join(repr(round(-0.15 + 0.30 * i / (n - 1), 12)) for i in range(n))
with open(path, "w") as f:
    f.write(f"""[sweep]
axes = [
  {{ key = "gait.s", values = [{s}] }},
  {{ key = "gait.x2", values = [{x}] }},
]
[output]
trajectories = "all"
""")
EOF

echo "trajectories = \"all\" sweep of $((side * side)) designs ($side x $side)${shard:+, shard $shard}, $(nproc) cores, $(date -u +%FT%TZ)"
printf '%-28s %8s %8s %8s %8s %8s %8s %9s %10s %7s %7s %9s %8s %7s %9s\n' binary "wall s" "compute" "compress" "write s" "file MB" "MB/s" "MB/s run" "designs/s" "RSS MB" "read 1" "e2e/comp" "e2e/cpu" "alone" "e2e/alone"
alone_bin="${PIPEWALKER_BUILD_DIR:-$here/build}/bin/compress_alone"
[ -x "$alone_bin" ] || { echo "$0: $alone_bin not built (cmake --build build --target compress_alone)" >&2; exit 2; }
i=0
for _ in $(seq "$repeats"); do
for b in "$@"; do
  i=$((i + 1))
  out="$work/out$i.h5"
  /usr/bin/time -f "%e %M" -o "$work/time$i" "$b" sweep "$work/job.toml" -o "$out" --force ${shard:+--shard "$shard"} \
    >/dev/null 2>"$work/err$i"
  read -r wall rss_kb <"$work/time$i"
  PYTHONPATH="${PIPEWALKER_BUILD_DIR:-$here/build}/python" /usr/bin/python3 - "$b" "$out" "$wall" "$rss_kb" "$work/err$i" "$alone_bin" "$work/summary" <<'EOF'
import os, re, subprocess, sys, h5py
b, out, wall, rss_kb, alone_bin = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4]), sys.argv[6]
err = open(sys.argv[5]).read()
m = re.search(r"compressed by the workers in ([0-9.e+-]+) s", err)
compress = float(m.group(1)) if m else 0.0
m = re.search(r"compressed by the workers in [0-9.e+-]+ s \(([0-9.e+-]+) s of CPU\)", err)
t = re.search(r"designs/s, ([0-9]+) threads?\)", err)
e2e_cpu = "%.2f" % (float(m.group(1)) / int(t.group(1)) / wall) if m and t else "-"
with h5py.File(out, "r") as f:
    a = f.attrs
    shard = a["kind"] == "sweep_partial"
    n = int(f["design"].shape[0]) if shard else int(a["n_designs"])  # designs in this file
    compute = float(a["compute_seconds"]); write = float(a["write_seconds"])
    stored = f["trajectories/design"][()]
    pick = int(stored[len(stored) * 2 // 3])
size_mb = os.path.getsize(out) / 1e6
# one design read back in a fresh interpreter (imports excluded from the timing); not for shards
read1 = "-"
if not shard:
    code = ("import time, pipewalker.results as r; t=time.perf_counter(); "
            f"s=r.design_step({out!r}, {pick}); s['q'].values; print(time.perf_counter()-t)")
    read1 = "%.3f" % float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                                          env=dict(os.environ)).stdout.split()[-1])
alone_line = subprocess.run([alone_bin, out, t.group(1) if t else "2", "3"], capture_output=True, text=True, check=True).stdout
alone = float(re.search(r"compression alone: ([0-9.]+) s wall", alone_line).group(1))
name = b if len(b) <= 28 else "..." + b[-25:]
print(f"{name:<28} {wall:8.2f} {compute:8.2f} {compress:8.2f} {write:8.2f} {size_mb:8.1f} {size_mb / max(write, 1e-9):8.0f} "
      f"{size_mb / wall:9.0f} {n / wall:10.0f} {rss_kb / 1024:7.0f} {read1:>7} {compress / wall:9.2f} {e2e_cpu:>8} "
      f"{alone:7.2f} {alone / wall:9.2f}")
with open(sys.argv[7], "a") as f:
    f.write(f"{b}\t{wall}\t{alone}\n")
EOF
  rm -f "$out"
done
done
# With -r 2 or more: per binary, the medians of its runs (the figures least moved by a run the
# machine slowed): wall, alone, and e2e/alone of the medians.
if ((repeats > 1)); then
  /usr/bin/python3 - "$work/summary" <<'EOF'
import sys, statistics
runs = {}
for line in open(sys.argv[1]):
    b, wall, alone = line.rstrip("\n").split("\t")
    runs.setdefault(b, []).append((float(wall), float(alone)))
print("medians of the runs:")
for b, r in runs.items():
    w, a = statistics.median(x for x, _ in r), statistics.median(y for _, y in r)
    name = b if len(b) <= 28 else "..." + b[-25:]
    print(f"  {name:<28} wall {w:.3f} s, alone {a:.3f} s, e2e/alone {a / w:.2f} ({len(r)} runs)")
EOF
fi
