#!/usr/bin/env bash
# Run the demo preset, dry and wet, into runs/drum_dry_demo and runs/drum_wet_demo.
#
#   cases/run_demo.sh [--preset demo|test|full] [--np N] [--sequential]
#
# Default: both cases at the same time, one MPI rank each (2 cores busy; the fastest way on a
# 2-core machine, docs/drum-cases.md).  --sequential: one case after the other with -np N.
# Environment: LIGGGHTS_BIN (default build/liggghts), MODEL (lsd|stock, default lsd).
# Prints the cases' progress lines (revolutions, rate, ETA) while they run, then the run folders
# and the wall time of each case; the postprocessing (drumpost report) is run by `make demo`
# afterwards.  An earlier run in a run folder is replaced (-var overwrite 1).
set -euo pipefail

preset=demo
np=1
sequential=0
while [ $# -gt 0 ]; do
  case "$1" in
    --preset) preset="$2"; shift 2 ;;
    --np) np="$2"; shift 2 ;;
    --sequential) sequential=1; shift ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "run_demo.sh: unknown argument '$1' (allowed: --preset demo|test|full, --np N, --sequential)" >&2; exit 2 ;;
  esac
done
case "$preset" in demo|test|full) ;; *) echo "run_demo.sh: --preset must be demo, test or full (got '$preset')" >&2; exit 2 ;; esac

repo="$(cd "$(dirname "$0")/.." && pwd)"
bin="${LIGGGHTS_BIN:-$repo/build/liggghts}"
model="${MODEL:-lsd}"
[ -x "$bin" ] || { echo "run_demo.sh: LIGGGHTS binary '$bin' not found (build it or set LIGGGHTS_BIN)" >&2; exit 1; }
mkdir -p "$repo/runs"
cd "$repo"

run_case() {  # $1 = drum_dry | drum_wet
  local case="$1" rundir="runs/${1}_${preset}" start end
  local cmd=("$bin" -log none -in "cases/$case.in" -var preset "$preset" -var model "$model"
             -var casedir "$repo/cases" -var meshdir "$repo/meshes" -var rundir "$rundir"
             -var overwrite 1)
  if [ "$np" -gt 1 ]; then
    cmd=(mpirun --allow-run-as-root -np "$np" "${cmd[@]}")
  fi
  [ -e "$rundir" ] && echo "run_demo.sh: replacing the previous run folder $rundir"
  start=$(date +%s)
  "${cmd[@]}" > "runs/${case}_${preset}.screen" 2>&1 || {
    echo "run_demo.sh: $case failed, see runs/${case}_${preset}.screen" >&2; return 1; }
  end=$(date +%s)
  echo "$case ($preset, np $np): $((end - start)) s wall, outputs in $rundir"
}

# the newest complete "drum: progress" line of each running case when it changes, every 10 s
show_progress() {  # $1 = pid to watch, rest = cases
  local pid="$1" c line; shift
  local -A last=()
  while kill -0 "$pid" 2>/dev/null; do
    sleep 10
    for c in "$@"; do
      line="$(grep -a 'drum: progress.* h$' "runs/${c}_${preset}.screen" 2>/dev/null | tail -n 1)" || true
      if [ -n "$line" ] && [ "$line" != "${last[$c]:-}" ]; then echo "$c: ${line#drum: }"; last[$c]="$line"; fi
    done
  done
}

if [ "$sequential" -eq 1 ]; then
  run_case drum_dry & pid=$!; show_progress "$pid" drum_dry & mon=$!; wait "$pid"; kill "$mon" 2>/dev/null || true
  run_case drum_wet & pid=$!; show_progress "$pid" drum_wet & mon=$!; wait "$pid"; kill "$mon" 2>/dev/null || true
else
  run_case drum_dry & pid_dry=$!
  run_case drum_wet & pid_wet=$!
  show_progress "$$" drum_dry drum_wet & pid_mon=$!
  status=0
  wait "$pid_dry" || status=1
  wait "$pid_wet" || status=1
  kill "$pid_mon" 2>/dev/null || true
  [ "$status" -eq 0 ] || exit 1
fi
echo "run folders: $repo/runs/drum_dry_$preset $repo/runs/drum_wet_$preset"
