#!/bin/bash
# scripts/slurm/sweep-array.sbatch — one Slurm array task = one shard of a pipewalker sweep (or
# of a sensitivity or uncertainty study: PW_COMMAND).
#
#   sbatch --array=1-N sweep-array.sbatch JOB.toml OUTDIR N [PIPEWALKER] [-- SWEEP_ARGS...]
#
# Task K runs
#   pipewalker COMMAND JOB.toml --shard K/N --resume -o OUTDIR/shard-K-of-N.h5 -j $SLURM_CPUS_PER_TASK
# with COMMAND = $PW_COMMAND: sweep (the default), sensitivity or uncertainty (the job's
# [sensitivity] / [uncertainty] study, whose shards merge like a sweep's).
# Its progress goes to the task's Slurm log (no terminal there): a start line (designs, chunks,
# threads), then done/total, rate and ETA every PIPEWALKER_PROGRESS_SECONDS (default 10 s).
# Instead of arguments, the environment may give PW_JOB, PW_OUTDIR, PW_NSHARDS, PW_EXE
# (sbatch --export=ALL,PW_JOB=...,...); arguments win. PIPEWALKER defaults to PW_EXE, else
# `pipewalker` on PATH. SWEEP_ARGS go to `pipewalker sweep` (e.g. --set solver.dv=0.0005).
# Relative paths are relative to the submission directory. N is the number of shards of the
# whole sweep, not the size of this array: to redo task 2 alone, `sbatch --array=2 ... JOB OUTDIR N`;
# --resume makes it continue from the chunks a cancelled/failed/timed-out run left in
# OUTDIR/shard-K-of-N.h5.chunks/ (and exit at once if that shard is already complete).
# Normally submitted by scripts/slurm/submit.sh, which also sets --output to OUTDIR/logs/.
#
# Defaults below are for one shard per task on a multi-core node; override on the sbatch command
# line (--cpus-per-task, --time, --partition, --account, ...). SIGTERM (scancel, time limit)
# makes pipewalker stop between blocks of designs, keeping every finished chunk.
#SBATCH --job-name=pw-sweep
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=pw-sweep-%A_%a.out
set -euo pipefail

die() {
  echo "sweep-array.sbatch: error: $*" >&2
  exit 2
}

job=${PW_JOB:-}
outdir=${PW_OUTDIR:-}
nshards=${PW_NSHARDS:-}
exe=${PW_EXE:-}
command=${PW_COMMAND:-sweep}
[[ $# -ge 1 && $1 != -- ]] && { job=$1; shift; }
[[ $# -ge 1 && $1 != -- ]] && { outdir=$1; shift; }
[[ $# -ge 1 && $1 != -- ]] && { nshards=$1; shift; }
[[ $# -ge 1 && $1 != -- ]] && { exe=$1; shift; }
[[ $# -ge 1 && $1 == -- ]] && shift
extra=("$@")

[[ -n $job && -n $outdir && -n $nshards ]] ||
  die "usage: sbatch --array=1-N sweep-array.sbatch JOB.toml OUTDIR N [PIPEWALKER] [-- SWEEP_ARGS...] (or PW_JOB, PW_OUTDIR, PW_NSHARDS, PW_EXE)"
[[ $nshards =~ ^[1-9][0-9]*$ ]] || die "number of shards: expected a positive integer, got '$nshards'"
[[ $command == sweep || $command == sensitivity || $command == uncertainty ]] ||
  die "PW_COMMAND: expected sweep, sensitivity or uncertainty, got '$command'"
[[ -n ${SLURM_ARRAY_TASK_ID:-} ]] || die "not an array task (SLURM_ARRAY_TASK_ID unset): submit with sbatch --array=1-$nshards"
k=$((SLURM_ARRAY_TASK_ID))
((k >= 1 && k <= nshards)) || die "array task $k is outside 1..$nshards (the array indices are the shard numbers 1..N)"
if [[ -z $exe ]]; then
  exe=$(command -v pipewalker) || die "no pipewalker on PATH: pass its path as 4th argument or PW_EXE"
fi
[[ -x $exe ]] || die "pipewalker executable '$exe' not found or not executable"
[[ -r $job ]] || die "job file '$job' not readable (from $(pwd))"
mkdir -p "$outdir" || die "cannot create output directory '$outdir'"

threads=${SLURM_CPUS_PER_TASK:-$(nproc)}
out=$outdir/shard-$k-of-$nshards.h5
chunks=$out.chunks
cmd=("$exe" "$command" "$job" --shard "$k/$nshards" --resume -o "$out" -j "$threads" "${extra[@]}")

echo "pipewalker $command shard $k/$nshards: array job ${SLURM_ARRAY_JOB_ID:-?} task $k (job ${SLURM_JOB_ID:-?}) on $(hostname -s), $threads CPUs, $(date -u +%FT%TZ)"
if [[ -e $out && ! -d $chunks ]]; then
  echo "shard file $out exists: already complete if it belongs to this job (pipewalker checks)"
elif [[ -d $chunks ]]; then
  n=$(find "$chunks" -maxdepth 1 -name 'chunk-*.h5' | wc -l)
  echo "resuming: $n chunk files of an earlier run in $chunks"
fi
echo "+ ${cmd[*]}"
# exec: the signals of scancel and of the time limit reach pipewalker directly; its exit code is
# the task's (0 done, 2 bad input, 130 interrupted — finished chunks kept for --resume).
exec "${cmd[@]}"
