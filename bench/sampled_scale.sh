#!/usr/bin/env bash
# Issue 22, item 16: a sampled [sweep] set's memory and speed at n = 10^6, 10^7, 10^8, side by
# side for several pipewalker binaries in one run (alternately, so a busy machine slows each
# alike). Each run is a Sobol (or -m METHOD) set over three axes, trajectories "none", cheap
# designs (solver.samples = 20), stopped after K chunk files by the test hook
# PIPEWALKER_TEST_HOOK=stop-after-chunk=K (sweep/test_hook.hpp), so 10^8 takes seconds; a run
# still short of its K chunks after -t SECONDS is killed (printed "killed": e.g. a binary that
# generates every point before the first chunk). Printed per run: peak RSS (/usr/bin/time's
# maximum resident set), wall seconds, designs computed and designs/s (computed / wall, setup
# included: that is where a set held whole costs).
#
#   bench/sampled_scale.sh [-k CHUNKS] [-r REPEATS] [-m METHOD] [-t SECONDS] [-n "N1 N2 ..."] BINARY [BINARY...]
set -euo pipefail
chunks=100
repeats=1
method=sobol
limit=120
sizes="1000000 10000000 100000000"
usage="usage: $0 [-k CHUNKS] [-r REPEATS] [-m sobol|lhs|random] [-t SECONDS] [-n \"N...\"] BINARY [BINARY...]"
while getopts "k:r:m:t:n:" o; do
  case "$o" in
    k) chunks="$OPTARG" ;;
    r) repeats="$OPTARG" ;;
    m) method="$OPTARG" ;;
    t) limit="$OPTARG" ;;
    n) sizes="$OPTARG" ;;
    *) echo "$usage" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || { echo "$usage" >&2; exit 2; }
work="$(mktemp -d "${TMPDIR:-/tmp}/pw-sampled.XXXXXX")"
trap 'rm -rf "$work"' EXIT
printf '%-10s %-7s %-40s %10s %8s %10s %10s\n' n method binary peak_MB wall designs designs/s
for ((r = 0; r < repeats; ++r)); do
  for n in $sizes; do
    printf '[gait]\ntau_ratio = 0.05\n[solver]\nsamples = 20\n[sweep]\nsampling = { method = "%s", n = %s, seed = 7 }\naxes = [ { key = "gait.s", lower = 0.05, upper = 0.40 }, { key = "gait.x2", lower = -0.15, upper = 0.15 }, { key = "gait.tau_ratio", lower = 0.04, upper = 0.06 } ]\n' \
      "$method" "$n" > "$work/job.toml"
    for b in "$@"; do
      out="$work/out.h5"
      rm -rf "$out" "$out.chunks"
      log=$( { PIPEWALKER_TEST_HOOK="stop-after-chunk=$chunks" /usr/bin/time -f "RSS %M WALL %e" \
               timeout -s KILL "$limit" "$b" sweep "$work/job.toml" -o "$out" -j 2 --force >/dev/null; } 2>&1 || true)
      rss=$(echo "$log" | sed -n 's/^RSS \([0-9]*\) WALL.*/\1/p' | tail -1)
      wall=$(echo "$log" | sed -n 's/^RSS [0-9]* WALL \([0-9.]*\)/\1/p' | tail -1)
      done_chunks=$(echo "$log" | sed -n 's/.*interrupted: \([0-9]*\) of [0-9]* chunks done.*/\1/p' | tail -1)
      if [ -z "$done_chunks" ] || [ -z "$rss" ]; then
        printf '%-10s %-7s %-40s %10s %8s %10s %10s\n' "$n" "$method" "$b" "${rss:+$((rss / 1024))}" "killed" "-" "-"
        continue
      fi
      # designs computed: the chunks done times the chunk size (the manifest's; every done chunk
      # is a full one at these n)
      chunk=$(sed -n 's/^chunk_size \([0-9]*\)$/\1/p' "$out.chunks/MANIFEST")
      designs=$((done_chunks * chunk))
      rate=$(/usr/bin/python3 -c "print(f'{$designs / max($wall, 0.01):.0f}')")
      printf '%-10s %-7s %-40s %10s %8s %10s %10s\n' "$n" "$method" "$b" "$((rss / 1024))" "$wall" "$designs" "$rate"
    done
  done
done
