#!/bin/bash
# scripts/slurm/merge.sbatch — assemble the shards of a sweep array job into one file.
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID merge.sbatch OUTDIR N [PIPEWALKER [MERGED.h5]]
#
# Runs `pipewalker merge MERGED.h5 OUTDIR/shard-1-of-N.h5 ... OUTDIR/shard-N-of-N.h5 --force`;
# the result is identical to a one-machine `pipewalker sweep` of the job. MERGED defaults to
# OUTDIR/merged.h5 (submit.sh passes OUTDIR/<job stem>.h5). --force: the merged file is a pure
# function of the shards, so a merge re-run after resubmitting a task replaces the earlier one.
# pipewalker refuses (exit 2, naming them) missing, unfinished or duplicate shards and shards
# of another job. Environment instead of arguments: PW_OUTDIR, PW_NSHARDS, PW_EXE, PW_MERGED.
# With PW_COMMAND = sensitivity or uncertainty and PW_JOB (the job file; submit.sh sets both), the
# merged file's indices or estimates follow in the log, and as JSON in MERGED.json
# (`pipewalker COMMAND JOB -o MERGED --resume [--json]`: read from the file, nothing recomputed).
#SBATCH --job-name=pw-merge
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=pw-merge-%j.out
set -euo pipefail

die() {
  echo "merge.sbatch: error: $*" >&2
  exit 2
}

outdir=${1:-${PW_OUTDIR:-}}
nshards=${2:-${PW_NSHARDS:-}}
exe=${3:-${PW_EXE:-}}
merged=${4:-${PW_MERGED:-}}
[[ -n $outdir && -n $nshards ]] ||
  die "usage: sbatch --dependency=afterok:ARRAY_JOB merge.sbatch OUTDIR N [PIPEWALKER [MERGED.h5]] (or PW_OUTDIR, PW_NSHARDS, PW_EXE, PW_MERGED)"
[[ $nshards =~ ^[1-9][0-9]*$ ]] || die "number of shards: expected a positive integer, got '$nshards'"
if [[ -z $exe ]]; then
  exe=$(command -v pipewalker) || die "no pipewalker on PATH: pass its path as 3rd argument or PW_EXE"
fi
[[ -x $exe ]] || die "pipewalker executable '$exe' not found or not executable"
merged=${merged:-$outdir/merged.h5}

shards=()
for ((k = 1; k <= nshards; ++k)); do shards+=("$outdir/shard-$k-of-$nshards.h5"); done
echo "pipewalker merge of $nshards shards in $outdir: job ${SLURM_JOB_ID:-?} on $(hostname -s), $(date -u +%FT%TZ)"
echo "+ $exe merge $merged $outdir/shard-{1..$nshards}-of-$nshards.h5 --force"
"$exe" merge "$merged" "${shards[@]}" --force
echo "done: $merged"
command=${PW_COMMAND:-sweep}
if [[ $command == sensitivity || $command == uncertainty ]]; then
  [[ -n ${PW_JOB:-} && -r ${PW_JOB:-} ]] || die "PW_COMMAND=$command needs PW_JOB, the job file, to print the $command results"
  echo "+ $exe $command $PW_JOB -o $merged --resume"
  "$exe" "$command" "$PW_JOB" -o "$merged" --resume -q
  "$exe" "$command" "$PW_JOB" -o "$merged" --resume -q --json >"${merged%.h5}.json"
  echo "done: ${merged%.h5}.json"
fi
