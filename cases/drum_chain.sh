#!/bin/sh
# Run a drum case to its end in segments: each segment starts the run (new folder) or resumes it
# from its newest complete checkpoint (-var resume 1), until checkpoints.txt says finished.
#
#   cases/drum_chain.sh [--np N] [--once] [--segment-seconds S] [--max-failures K] \
#       CASE_INPUT [-var NAME VALUE ...]
#
#   cases/drum_chain.sh --np 16 cases/drum_wet.in -var preset full
#
# --np N             ranks (mpirun -n N; default 1 = no mpirun).  $MPIRUN overrides "mpirun"
#                    (e.g. "mpirun --allow-run-as-root", or srun).
# --once             one segment only (the Slurm chain, cases/drum_slurm.sh, runs one per job)
# --status           print the run folder's state (none, started, resumable, finished) and exit
# --segment-seconds  kill each segment after S s (timeout -s KILL), as a batch time limit would
# --max-failures K   stop after K segments in a row that end without a new checkpoint (default 2)
# Binary: $LIGGGHTS_BIN (default build/liggghts).  Run from the repository root (or pass
# -var casedir / -var meshdir).  The run folder is -var rundir, else runs/<case>_<preset>.
# Killing the chain and starting it again continues the run; a finished run ends it at once.
# Exit status 0 when the run is finished.
set -eu

np=1 once=0 seg=0 maxfail=2 status_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --np) np="$2"; shift 2 ;;
    --once) once=1; shift ;;
    --status) status_only=1; shift ;;
    --segment-seconds) seg="$2"; shift 2 ;;
    --max-failures) maxfail="$2"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    -*) echo "drum_chain.sh: unknown option '$1' (allowed: --np N, --once, --segment-seconds S, --max-failures K)" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -ge 1 ] || { echo "drum_chain.sh: no case input given (e.g. cases/drum_wet.in)" >&2; exit 2; }
input="$1"; shift
[ -f "$input" ] || { echo "drum_chain.sh: case input '$input' not found" >&2; exit 2; }
here="$(cd "$(dirname "$0")" && pwd)"
bin="${LIGGGHTS_BIN:-build/liggghts}"

# run folder as drum_common.in derives it: -var rundir, else runs/<case>_<preset>
case_name="$(basename "$input" .in)" preset=full rundir=""
n=$#; i=1
while [ $i -le $n ]; do
  eval "a=\${$i}"
  if [ "$a" = "-var" ] && [ $((i + 2)) -le $n ]; then
    eval "k=\${$((i + 1))} v=\${$((i + 2))}"
    case "$k" in
      rundir) rundir="$v" ;; preset) preset="$v" ;;
      resume|overwrite) echo "drum_chain.sh: do not pass -var $k, the chain sets it" >&2; exit 2 ;;
    esac
  fi
  i=$((i + 1))
done
[ -n "$rundir" ] || rundir="runs/${case_name}_${preset}"
if [ "$status_only" = 1 ]; then sh "$here/drum_run.sh" status "$rundir"; exit 0; fi

newest_step() { awk '$1 == "checkpoint" {s = $3} END {print (s == "" ? -1 : s)}' "$rundir/checkpoints.txt" 2>/dev/null || echo -1; }

[ -x "$bin" ] || { echo "drum_chain.sh: LIGGGHTS binary '$bin' not found (build it or set LIGGGHTS_BIN)" >&2; exit 1; }
fails=0 segment=0
while :; do
  st="$(sh "$here/drum_run.sh" status "$rundir")"
  case "$st" in
    finished) echo "drum_chain.sh: run in $rundir is finished"; exit 0 ;;
    resumable) flags="-var resume 1" ;;
    started) flags="-var overwrite 1"   # a run that ended before its first checkpoint starts again
      echo "drum_chain.sh: $rundir has no complete checkpoint, starting it again" ;;
    none) flags="" ;;
  esac
  segment=$((segment + 1))
  before="$(newest_step)"
  echo "drum_chain.sh: segment $segment ($st) of $input in $rundir, from checkpoint step $before"
  pre=""
  [ "$seg" != 0 ] && pre="timeout -s KILL $seg"
  [ "$np" -gt 1 ] && pre="$pre ${MPIRUN:-mpirun} -n $np"
  set +e
  # shellcheck disable=SC2086
  $pre "$bin" -in "$input" "$@" $flags
  rc=$?
  set -e
  after="$(newest_step)"
  echo "drum_chain.sh: segment $segment ended (exit $rc), newest checkpoint step $after"
  [ "$once" = 1 ] && { [ "$(sh "$here/drum_run.sh" status "$rundir")" = finished ] && exit 0; exit "$rc"; }
  if [ "$after" = "$before" ]; then
    fails=$((fails + 1))
    if [ "$fails" -ge "$maxfail" ]; then
      echo "drum_chain.sh: $fails segments in a row without a new checkpoint: stopping (see $rundir/log.liggghts)" >&2
      exit 1
    fi
  else
    fails=0
  fi
done
