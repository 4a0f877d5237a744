#!/usr/bin/env bash
# scripts/slurm/submit.sh JOB.toml OUTDIR NSHARDS [--command C] [--tasks LIST | --merge-only] [-- SBATCH_ARGS...]
#
# Submits a pipewalker sweep as a Slurm array job of NSHARDS tasks (sweep-array.sbatch, task K
# computes shard K/NSHARDS into OUTDIR/shard-K-of-NSHARDS.h5) and a merge job
# (merge.sbatch, --dependency=afterok on the array) writing OUTDIR/<job stem>.h5, identical to
# a one-machine `pipewalker sweep JOB.toml`. Logs go to OUTDIR/logs/.
#
#   --command C    the study: sweep (default), sensitivity or uncertainty (the job's
#                  [sensitivity] / [uncertainty]); the merge then also writes the indices or
#                  estimates to its log and OUTDIR/<job stem>.json
#   --tasks LIST   resubmit only these tasks (sbatch --array=LIST, e.g. 2 or 2,5 or 3-4); they
#                  resume from the chunks their earlier run kept; a new merge follows them (and
#                  any still-queued tasks of earlier submissions of this OUTDIR).
#   --merge-only   submit only the merge (e.g. after all shards are done).
#   -- ARGS        more sbatch options for both jobs: --partition=..., --account=..., --qos=...
#
# Environment:
#   PW_EXE            the pipewalker executable (default: pipewalker on PATH, else
#                     <repo>/build/bin/pipewalker); must be on storage every node sees
#   PW_CPUS_PER_TASK  CPUs (threads) per array task (default: sweep-array.sbatch's, 4)
#   PW_TIME           time limit per array task, e.g. 02:00:00 (default: the script's, 4 h)
#   PW_MERGE_TIME     time limit of the merge (default: the script's, 1 h)
#   PW_SWEEP_ARGS     extra `pipewalker sweep` arguments, split at spaces (e.g. "--set solver.dv=0.0005")
#
# Prints `array_job=ID` and `merge_job=ID` lines (for scripts), then how to watch and resubmit.
set -euo pipefail

me=submit.sh
die() {
  echo "$me: error: $*" >&2
  exit 2
}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)

usage="usage: $me JOB.toml OUTDIR NSHARDS [--command sweep|sensitivity|uncertainty] [--tasks LIST | --merge-only] [-- SBATCH_ARGS...]"
[[ $# -ge 3 ]] || die "$usage"
job=$1 outdir=$2 nshards=$3
shift 3
tasks="" merge_only=0 command=${PW_COMMAND:-sweep}
while [[ $# -gt 0 ]]; do
  case $1 in
    --command) [[ $# -ge 2 ]] || die "--command needs sweep, sensitivity or uncertainty"; command=$2; shift 2 ;;
    --command=*) command=${1#--command=}; shift ;;
    --tasks) [[ $# -ge 2 ]] || die "--tasks needs a list, e.g. --tasks 2,5"; tasks=$2; shift 2 ;;
    --tasks=*) tasks=${1#--tasks=}; shift ;;
    --merge-only) merge_only=1; shift ;;
    --) shift; break ;;
    *) die "unknown argument '$1'; $usage" ;;
  esac
done
sbatch_extra=("$@")

command -v sbatch >/dev/null || die "sbatch not found: run on a Slurm login node (or start scripts/slurm/local-cluster.sh)"
[[ $nshards =~ ^[1-9][0-9]*$ ]] || die "NSHARDS: expected a positive integer, got '$nshards'"
[[ $command == sweep || $command == sensitivity || $command == uncertainty ]] ||
  die "--command: expected sweep, sensitivity or uncertainty, got '$command'"
[[ -r $job ]] || die "job file '$job' not readable"
[[ -z $tasks || $tasks =~ ^[0-9][0-9,-]*$ ]] || die "--tasks: expected an sbatch --array list like 2 or 2,5 or 3-4, got '$tasks'"
job=$(realpath "$job")
# Both jobs see the study and the job file (sbatch passes the environment on).
export PW_COMMAND=$command PW_JOB=$job
mkdir -p "$outdir/logs"
outdir=$(realpath "$outdir")

exe=${PW_EXE:-}
if [[ -z $exe ]]; then
  exe=$(command -v pipewalker || true)
  [[ -n $exe ]] || exe=$repo/build/bin/pipewalker
fi
[[ -x $exe ]] || die "pipewalker executable '$exe' not found: build it or set PW_EXE"
exe=$(realpath "$exe")

stem=$(basename "$job")
stem=${stem%.*}
merged=$outdir/$stem.h5
sweep_name=pw-$command-$stem
merge_name=pw-merge-$stem

array_opts=(--parsable --job-name="$sweep_name" --output="$outdir/logs/sweep-%A_%a.out")
[[ -n ${PW_CPUS_PER_TASK:-} ]] && array_opts+=(--cpus-per-task="$PW_CPUS_PER_TASK")
[[ -n ${PW_TIME:-} ]] && array_opts+=(--time="$PW_TIME")
merge_opts=(--parsable --job-name="$merge_name" --output="$outdir/logs/merge-%j.out" --kill-on-invalid-dep=yes)
[[ -n ${PW_MERGE_TIME:-} ]] && merge_opts+=(--time="$PW_MERGE_TIME")
sweep_args=()
[[ -n ${PW_SWEEP_ARGS:-} ]] && read -r -a sweep_args <<<"$PW_SWEEP_ARGS"

# Unfinished array jobs of earlier submissions into this OUTDIR (tagged with --comment): a new
# merge waits for them too.
tag="pipewalker-sweep:$outdir"
array_opts+=(--comment="$tag")
earlier=()
while IFS='|' read -r id comment; do
  if [[ $comment == "$tag" ]]; then earlier+=("$id"); fi
done < <(squeue -h -o '%F|%k' 2>/dev/null | sort -u)

array_id=""
if ((merge_only == 0)); then
  array_list=${tasks:-1-$nshards}
  array_id=$(sbatch "${array_opts[@]}" --array="$array_list" "${sbatch_extra[@]}" \
    "$here/sweep-array.sbatch" "$job" "$outdir" "$nshards" "$exe" -- "${sweep_args[@]}") ||
    die "sbatch of the array job failed"
  array_id=${array_id%%;*}
  echo "array_job=$array_id"
fi

dep=""
[[ -n $array_id ]] && dep="afterok:$array_id"
if ((${#earlier[@]} > 0)); then
  ids=$(printf ':%s' "${earlier[@]}")
  dep=${dep:+$dep,}afterany$ids
fi
merge_id=$(sbatch "${merge_opts[@]}" ${dep:+--dependency="$dep"} "${sbatch_extra[@]}" \
  "$here/merge.sbatch" "$outdir" "$nshards" "$exe" "$merged") || die "sbatch of the merge job failed"
merge_id=${merge_id%%;*}
echo "merge_job=$merge_id"

rel=$here/submit.sh
{
  echo
  if [[ -n $array_id ]]; then
    echo "$command $job in $nshards shards: array job $array_id (tasks ${tasks:-1-$nshards}) -> $outdir/shard-K-of-$nshards.h5"
  fi
  echo "merge job $merge_id${dep:+ (after $dep)} -> $merged"
  echo
  echo "watch:     squeue -j ${array_id:+$array_id,}$merge_id        (sacct -j ${array_id:-$merge_id} where accounting is on)"
  [[ -n $array_id ]] && echo "logs:      tail -f $outdir/logs/sweep-${array_id}_*.out"
  echo "           $outdir/logs/merge-$merge_id.out"
  echo "if a task fails, is cancelled or times out, its finished chunks are kept, and the merge is"
  echo "cancelled (kill-on-invalid-dep). Resubmit that task (it resumes) with a new merge:"
  echo "           $rel $job $outdir $nshards${command:+ --command $command} --tasks K"
  echo "which runs: PW_COMMAND=$command sbatch --array=K $here/sweep-array.sbatch $job $outdir $nshards $exe"
  echo "cancel:    scancel ${array_id:+$array_id }$merge_id"
} >&2
