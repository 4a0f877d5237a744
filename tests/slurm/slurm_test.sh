#!/usr/bin/env bash
# tests/slurm/slurm_test.sh PIPEWALKER SOURCE_DIR — a real Slurm array job on a single-node cluster.
#
# Starts scripts/slurm/local-cluster.sh (installing slurm-wlm and munge if missing and possible),
# runs a small sweep once in one process and as a 4-task array job + dependent merge
# (scripts/slurm/submit.sh), and checks the merged file is bit-identical to the one-process
# file, dataset by dataset. Then the same with task 2 cancelled mid-run and resubmitted alone
# (it resumes from its chunks). Also: merge refuses a missing shard and shards of two jobs
# (exit 2). And an uncertainty study (submit.sh --command uncertainty) as a 3-task array: the
# merged file equals the one-process file and the merge's JSON the one-process estimates. Without Slurm (not installed and not installable): prints "SKIPPED: Slurm
# unavailable: <reason>" and exits 77 (ctest SKIP_RETURN_CODE) — except with CI=true, where
# missing Slurm is installed or the test fails. PW_SLURM_KEEP=1 leaves the cluster running and
# the temporary directory in place.
set -eEuo pipefail
trap 'echo "FAILED: unexpected error (exit $?) at line $LINENO: $BASH_COMMAND" >&2' ERR

exe=${1:?usage: slurm_test.sh PIPEWALKER SOURCE_DIR}
src=${2:?usage: slurm_test.sh PIPEWALKER SOURCE_DIR}
exe=$(realpath "$exe")
src=$(realpath "$src")
slurm_dir=$src/scripts/slurm
cluster=$slurm_dir/local-cluster.sh
python=/usr/bin/python3
t_start=$SECONDS

ci=0
case ${CI:-} in true | TRUE | True | 1 | yes) ci=1 ;; esac

log() { echo "[slurm_test +$((SECONDS - t_start))s] $*"; }
fail() {
  echo "FAILED: $*" >&2
  exit 1
}
skip() {
  if ((ci)); then fail "CI=true: Slurm must be available, but: $*"; fi
  echo "SKIPPED: Slurm unavailable: $*"
  exit 77
}

# ---- Slurm present, or installed -----------------------------------------------------------
have_slurm() {
  local b
  for b in /usr/sbin/munged /usr/sbin/slurmctld /usr/sbin/slurmd /usr/bin/sbatch /usr/bin/squeue \
           /usr/bin/scontrol /usr/bin/scancel /usr/bin/sinfo; do
    [[ -x $b ]] || return 1
  done
}
if ! have_slurm; then
  [[ $(id -u) -eq 0 ]] || skip "slurm-wlm/munge not installed, and not root to install them"
  command -v apt-get >/dev/null || skip "slurm-wlm/munge not installed, and no apt-get"
  log "installing slurm-wlm munge (apt-get)"
  export DEBIAN_FRONTEND=noninteractive
  apt_log=$(mktemp)
  if ! apt-get install -y slurm-wlm munge >"$apt_log" 2>&1; then
    apt-get update >>"$apt_log" 2>&1 || true
    if ! apt-get install -y slurm-wlm munge >>"$apt_log" 2>&1; then
      tail -n 5 "$apt_log" >&2
      skip "apt-get install -y slurm-wlm munge failed: $(tail -n 1 "$apt_log")"
    fi
  fi
  rm -f "$apt_log"
  have_slurm || skip "slurm-wlm/munge installed, but their programs are missing"
fi
[[ $(id -u) -eq 0 ]] || skip "not root: cannot start a local slurmctld/slurmd (scripts/slurm/local-cluster.sh needs root)"
[[ -x $python ]] && $python -c 'import h5py, numpy' 2>/dev/null || fail "$python with h5py and numpy is required"
[[ -x $exe ]] || fail "pipewalker executable '$exe' not found"

# ---- the cluster, a temporary directory, cleanup ---------------------------------------------
tmp=$(mktemp -d "${TMPDIR:-/tmp}/pw-slurm-test.XXXXXX")
ok=0
cleanup() {
  local rc=$?
  trap - ERR
  set +e
  for n in pw-sweep-slurmtest pw-uncertainty-slurmtest pw-merge-slurmtest; do scancel --name=$n >/dev/null 2>&1; done
  if [[ ${PW_SLURM_KEEP:-0} == 1 ]]; then
    log "PW_SLURM_KEEP=1: cluster left running, files in $tmp"
  else
    "$cluster" stop | sed 's/^/  /'
    if ((ok)); then rm -rf "$tmp"; else echo "files kept for inspection: $tmp" >&2; fi
  fi
  exit $rc
}
trap cleanup EXIT
trap 'exit 130' INT TERM

log "starting the local cluster"
"$cluster" start | sed 's/^/  /' || fail "scripts/slurm/local-cluster.sh start failed"
# leftovers of an earlier, interrupted run of this test
for n in pw-sweep-slurmtest pw-uncertainty-slurmtest pw-merge-slurmtest; do scancel --name=$n >/dev/null 2>&1 || true; done

# ---- the job: 19 x 19 x 11 = 3971 designs, scan mode (~10-15 s on one core) -------------------
job=$tmp/slurmtest.toml
cat >"$job" <<'EOF'
# tests/slurm/slurm_test.sh: a small sweep, computed once in one process and once as a Slurm array.
title = "slurm array test"

[pipe]
inclination = 0.0
roll = 0.0

[solver]
mode = "scan"

[sweep]
axes = [
  { key = "gait.s", from = 0.01, to = 0.46, step = 0.025 },
  { key = "gait.x2", from = 0.14, to = -0.13, step = -0.015 },
  { key = "robot.l2", from = 0.10, to = 0.20, step = 0.01 },
]
EOF
other=$tmp/other/slurmtest.toml  # another job (another grid), same file name
mkdir -p "$tmp/other"
sed 's/to = 0.20, step = 0.01/to = 0.12, step = 0.01/; s/to = 0.46/to = 0.11/' "$job" >"$other"

cat >"$tmp/compare.py" <<'EOF'
# compare.py A.h5 B.h5: every group, dataset (dtype, shape, layout, bytes) and attribute equal;
# root attributes about timing, creation time and threads ignored. References compared by name.
import sys
import h5py
import numpy as np

IGNORED_ROOT = {"created_utc", "history", "run_seconds", "compute_seconds", "write_seconds", "designs_per_second", "threads"}

def objects(f):
    out = {"/": f}
    f.visititems(lambda name, obj: out.__setitem__("/" + name, obj))
    return out

def attr_value(f, v):
    if isinstance(v, np.ndarray) and v.dtype.names:  # e.g. REFERENCE_LIST (dataset ref, dimension)
        return [tuple(attr_value(f, x[n]) for n in v.dtype.names) for x in v.ravel()]
    if isinstance(v, np.void) and v.dtype.names:
        return tuple(attr_value(f, v[n]) for n in v.dtype.names)
    if isinstance(v, np.ndarray) and v.dtype.kind == "O":
        return [attr_value(f, x) for x in v.ravel()]
    if isinstance(v, h5py.Reference):
        return ("ref", f[v].name if v else None)
    if isinstance(v, np.ndarray):
        return ("array", v.dtype.str, v.shape, v.tobytes())
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, (float, np.floating)) and np.isnan(v):  # _FillValue NaN equals itself here
        return "nan"
    return v

def main(a, b):
    fa, fb = h5py.File(a, "r"), h5py.File(b, "r")
    oa, ob = objects(fa), objects(fb)
    problems = []
    if set(oa) != set(ob):
        problems.append(f"objects only in {a}: {sorted(set(oa) - set(ob))}; only in {b}: {sorted(set(ob) - set(oa))}")
    n_ds = n_bytes = n_attrs = 0
    for name in sorted(set(oa) & set(ob)):
        x, y = oa[name], ob[name]
        if type(x) is not type(y):
            problems.append(f"{name}: {type(x).__name__} vs {type(y).__name__}")
            continue
        if isinstance(x, h5py.Dataset):
            n_ds += 1
            for what in ("dtype", "shape", "chunks", "compression", "compression_opts", "shuffle"):
                if getattr(x, what) != getattr(y, what):
                    problems.append(f"{name}: {what} {getattr(x, what)} vs {getattr(y, what)}")
            if x.dtype == y.dtype and x.shape == y.shape:
                vx, vy = x[()], y[()]
                if x.dtype.kind == "O" or h5py.check_string_dtype(x.dtype):
                    same = np.array_equal(np.asarray(vx, dtype=object), np.asarray(vy, dtype=object))
                else:
                    bx, by = np.asarray(vx).tobytes(), np.asarray(vy).tobytes()
                    same = bx == by
                    n_bytes += len(bx)
                if not same:
                    problems.append(f"{name}: contents differ")
        ka, kb = set(x.attrs), set(y.attrs)
        if name == "/":
            ka -= IGNORED_ROOT
            kb -= IGNORED_ROOT
        if ka != kb:
            problems.append(f"{name}: attributes only in {a}: {sorted(ka - kb)}; only in {b}: {sorted(kb - ka)}")
        for k in sorted(ka & kb):
            n_attrs += 1
            if attr_value(fa, x.attrs[k]) != attr_value(fb, y.attrs[k]):
                problems.append(f"{name}: attribute {k} differs: {x.attrs[k]!r} vs {y.attrs[k]!r}")
    if n_ds == 0:
        problems.append("no datasets")
    if problems:
        print(f"DIFFERENT: {a} vs {b}:")
        for p in problems[:40]:
            print("  " + p)
        return 1
    print(f"identical: {n_ds} datasets ({n_bytes} bytes), {n_attrs} attributes, {len(oa)} objects "
          f"(root attributes ignored: {', '.join(sorted(IGNORED_ROOT))})")
    return 0

sys.exit(main(sys.argv[1], sys.argv[2]))
EOF

# ---- Slurm helpers -----------------------------------------------------------------------------
# submit OUTDIR [submit.sh args...]: sets array_job, merge_job (the job file: $submit_job, default $job)
submit() {
  local out
  out=$(PW_EXE=$exe PW_CPUS_PER_TASK=1 PW_TIME=00:05:00 PW_MERGE_TIME=00:05:00 \
    "$slurm_dir/submit.sh" "${submit_job:-$job}" "$@" 2>"$tmp/submit.err") || {
    cat "$tmp/submit.err" >&2
    fail "submit.sh $* failed"
  }
  array_job=$(sed -n 's/^array_job=//p' <<<"$out")
  merge_job=$(sed -n 's/^merge_job=//p' <<<"$out")
  [[ -n $merge_job ]] || fail "submit.sh printed no merge_job= line: $out"
}
# job_states ID: "TASK:STATE:EXIT" per task (or per job)
job_states() {
  scontrol show job -o "$1" 2>/dev/null | while read -r line; do
    local st ex task
    st=$(grep -o 'JobState=[A-Z_]*' <<<"$line" | cut -d= -f2)
    ex=$(grep -o ' ExitCode=[0-9:]*' <<<"$line" | cut -d= -f2)
    task=$(grep -o 'ArrayTaskId=[^ ]*' <<<"$line" | cut -d= -f2 || true)
    echo "${task:--}:$st:$ex"
  done | sort
}
# wait_gone ID SECONDS: until squeue no longer lists the job (all its tasks)
wait_gone() {
  local id=$1 limit=$2 t0=$SECONDS
  while [[ -n $(squeue -h -j "$id" -o %i 2>/dev/null) ]]; do
    ((SECONDS - t0 < limit)) || {
      squeue >&2
      fail "job $id still queued/running after ${limit}s"
    }
    sleep 0.5
  done
}
capture() {  # capture CMD...: sets out (stdout+stderr) and rc, without tripping errexit/ERR
  if out=$("$@" 2>&1); then rc=0; else rc=$?; fi
}
expect_completed() {  # expect_completed ID WHAT
  local s bad
  s=$(job_states "$1")
  [[ -n $s ]] || fail "$2 (job $1): unknown to scontrol"
  bad=$(grep -v ':COMPLETED:0:0$' <<<"$s" || true)
  [[ -z $bad ]] || {
    cat "$tmp"/*/logs/* >&2 2>/dev/null || true
    fail "$2 (job $1) did not complete cleanly: $(tr '\n' ' ' <<<"$s")"
  }
}

# ---- 1. one process ------------------------------------------------------------------------
log "one-process reference: pipewalker sweep $job -o ref.h5"
t0=$SECONDS
"$exe" sweep "$job" -o "$tmp/ref.h5" || fail "one-process sweep failed"
ref_seconds=$((SECONDS - t0))
log "reference done in ${ref_seconds}s"

# ---- 2. array job + merge ------------------------------------------------------------------
log "scenario 1: 4-task array job and dependent merge (submit.sh)"
t0=$SECONDS
submit "$tmp/run1" 4
log "array job $array_job, merge job $merge_job"
wait_gone "$array_job" 150
wait_gone "$merge_job" 60
expect_completed "$array_job" "array job"
expect_completed "$merge_job" "merge job"
log "array + merge done in $((SECONDS - t0))s: $(job_states "$array_job" | tr '\n' ' ')"
for k in 1 2 3 4; do [[ -f $tmp/run1/shard-$k-of-4.h5 ]] || fail "shard $k missing"; done
$python "$tmp/compare.py" "$tmp/ref.h5" "$tmp/run1/slurmtest.h5" || fail "merged file differs from the one-process file"

# ---- 3. a task cancelled mid-run, resubmitted alone ------------------------------------------
log "scenario 2: cancel array task 2 mid-run, resubmit it alone (--resume), merge"
submit "$tmp/run2" 4
a2=$array_job m2=$merge_job
chunks=$tmp/run2/shard-2-of-4.h5.chunks
t0=$SECONDS
while :; do
  st=$(job_states "${a2}_2" | sed -n '1s/^[^:]*:\([A-Z_]*\):.*/\1/p')
  n=$(find "$chunks" -maxdepth 1 -name 'chunk-*.h5' 2>/dev/null | wc -l || true)
  [[ $st == RUNNING && $n -ge 1 ]] && break
  [[ -f $tmp/run2/shard-2-of-4.h5 ]] && fail "task 2 finished before it could be cancelled mid-run (state $st)"
  [[ $st == PENDING || $st == RUNNING || $st == CONFIGURING || -z $st ]] || fail "task ${a2}_2 is $st before the cancel"
  ((SECONDS - t0 < 90)) || fail "task ${a2}_2 not running with a finished chunk after 90 s (state $st)"
  sleep 0.1
done
scancel "${a2}_2"
log "cancelled ${a2}_2 while RUNNING with $n chunk(s) done"
wait_gone "$a2" 150
states=$(job_states "$a2")
grep -q '^2:CANCELLED:' <<<"$states" || fail "task 2 not CANCELLED: $(tr '\n' ' ' <<<"$states")"
[[ $(grep -c ':COMPLETED:0:0$' <<<"$states") -eq 3 ]] || fail "tasks 1,3,4 should complete: $(tr '\n' ' ' <<<"$states")"
[[ ! -e $tmp/run2/shard-2-of-4.h5 ]] || fail "cancelled task 2 left a finished shard file"
n_kept=$(find "$chunks" -maxdepth 1 -name 'chunk-*.h5' | wc -l)
((n_kept >= 1)) || fail "cancelled task 2 kept no chunks in $chunks"
# the merge behind the failed array never runs (cancelled: --kill-on-invalid-dep)
for _ in $(seq 40); do
  m2_state=$(job_states "$m2" | cut -d: -f2)
  [[ $m2_state == PENDING ]] || break
  sleep 0.25
done
[[ $m2_state == CANCELLED ]] || fail "merge job $m2 after a cancelled task: expected CANCELLED, got $m2_state"
[[ ! -e $tmp/run2/slurmtest.h5 ]] || fail "a merged file appeared although task 2 was cancelled"
log "array $a2: $(tr '\n' ' ' <<<"$states"); merge $m2 $m2_state; $n_kept chunk(s) of shard 2 kept"

# merging now names the unfinished shard
capture "$exe" merge "$tmp/early.h5" "$tmp"/run2/shard-{1..4}-of-4.h5
msg=$out
echo "  merge with shard 2 unfinished -> exit $rc: $(tr '\n' ' ' <<<"$msg")"
[[ $rc -eq 2 ]] || fail "merge with shard 2 unfinished: exit $rc, expected 2: $msg"
grep -q "unfinished" <<<"$msg" || fail "merge with shard 2 unfinished: unclear message: $msg"

submit "$tmp/run2" 4 --tasks 2
a3=$array_job m3=$merge_job
log "resubmitted task 2 as array job $a3 (sbatch --array=2), merge job $m3"
wait_gone "$a3" 120
wait_gone "$m3" 60
expect_completed "$a3" "resubmitted task 2"
expect_completed "$m3" "merge after resubmission"
grep -q "^resuming: [1-9][0-9]* chunk files" "$tmp"/run2/logs/sweep-"${a3}"_2.out ||
  fail "resubmitted task 2 did not resume from kept chunks: $(cat "$tmp"/run2/logs/sweep-"${a3}"_2.out)"
log "task 2 resumed: $(grep '^resuming' "$tmp"/run2/logs/sweep-"${a3}"_2.out)"
# The Slurm log keeps pipewalker's progress: the start line and the closing designs/s line.
grep -q "^sweep shard 2/4: [0-9,]* designs in [0-9,]* chunks.* thread" "$tmp"/run2/logs/sweep-"${a3}"_2.out ||
  fail "no progress start line in the Slurm log: $(cat "$tmp"/run2/logs/sweep-"${a3}"_2.out)"
grep -q "^sweep shard 2/4: .* designs (.*%), .* designs/s" "$tmp"/run2/logs/sweep-"${a3}"_2.out ||
  fail "no progress line (rate) in the Slurm log: $(cat "$tmp"/run2/logs/sweep-"${a3}"_2.out)"
$python "$tmp/compare.py" "$tmp/ref.h5" "$tmp/run2/slurmtest.h5" || fail "merged file after cancel+resubmit differs from the one-process file"

# ---- 4. merge refusals -------------------------------------------------------------------------
log "merge refusals: a missing shard, shards of two job files"
s=$tmp/run1
capture "$exe" merge "$tmp/missing.h5" "$s/shard-1-of-4.h5" "$s/shard-2-of-4.h5" "$s/shard-4-of-4.h5"
msg=$out
echo "  missing shard -> exit $rc: $(tr '\n' ' ' <<<"$msg")"
[[ $rc -eq 2 ]] || fail "merge with shard 3 missing: exit $rc, expected 2"
grep -q "missing shard(s) 3/4" <<<"$msg" || fail "merge with shard 3 missing: message does not name it"
[[ ! -e $tmp/missing.h5 ]] || fail "refused merge wrote its output"

"$exe" sweep "$other" --shard 3/4 -o "$tmp/other/shard-3-of-4.h5" --quiet -j 2 >/dev/null || fail "sweep of the other job failed"
capture "$exe" merge "$tmp/mixed.h5" "$s/shard-1-of-4.h5" "$s/shard-2-of-4.h5" "$tmp/other/shard-3-of-4.h5" \
  "$s/shard-4-of-4.h5"
msg=$out
echo "  shards of two jobs -> exit $rc: $(tr '\n' ' ' <<<"$msg")"
[[ $rc -eq 2 ]] || fail "merge of shards of two jobs: exit $rc, expected 2"
grep -q "different job" <<<"$msg" || fail "merge of shards of two jobs: message does not say so"
[[ ! -e $tmp/mixed.h5 ]] || fail "refused merge wrote its output"

# ---- 5. an uncertainty study as an array job -----------------------------------------------------
log "scenario 3: an uncertainty study (submit.sh --command uncertainty), 3 tasks"
mkdir -p "$tmp/unc"
cat >"$tmp/unc/slurmtest.toml" <<'EOF'
# tests/slurm/slurm_test.sh: an uncertainty study, once in one process and once as a Slurm array.
[uncertainty]
n = 9000
seed = 4
thresholds = [0.079]
parameters = [
  { key = "robot.l1", distribution = "normal", mean = 0.15, sd = 0.0005, truncate = 3 },
  { key = "robot.l2", distribution = "triangular", lower = 0.14, mode = 0.15, upper = 0.17 },
  { key = "env.mu", lower = 0.8, upper = 1.2 },
]
EOF
"$exe" uncertainty "$tmp/unc/slurmtest.toml" -o "$tmp/unc-ref.h5" -q --json >"$tmp/unc-ref.json" ||
  fail "one-process uncertainty failed"
submit_job=$tmp/unc/slurmtest.toml submit "$tmp/run3" 3 --command uncertainty
wait_gone "$array_job" 150
wait_gone "$merge_job" 60
expect_completed "$array_job" "uncertainty array job"
expect_completed "$merge_job" "uncertainty merge job"
grep -q "^pipewalker uncertainty shard 1/3" "$tmp"/run3/logs/sweep-"${array_job}"_1.out ||
  fail "task 1 did not run pipewalker uncertainty: $(cat "$tmp"/run3/logs/sweep-"${array_job}"_1.out)"
$python "$tmp/compare.py" "$tmp/unc-ref.h5" "$tmp/run3/slurmtest.h5" || fail "merged uncertainty file differs from the one-process file"
cmp -s "$tmp/unc-ref.json" "$tmp/run3/slurmtest.json" ||
  fail "the merge's estimates differ from the one-process ones: $(cat "$tmp/run3/slurmtest.json")"
grep -q "P(walks)" "$tmp"/run3/logs/merge-"${merge_job}".out || fail "the merge log has no estimates"
log "uncertainty array $array_job + merge $merge_job: file and estimates equal the one-process run"

ok=1
log "PASSED (one-process reference ${ref_seconds}s; total $((SECONDS - t_start))s)"
