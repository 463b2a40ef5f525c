#!/bin/sh
# Slurm job chain for a long drum run: each job runs one segment (cases/drum_chain.sh --once:
# new run, or resume from the newest complete checkpoint) and has already queued its successor,
# so the chain survives a job killed at its time limit; a job that finds the run finished ends
# the chain (and cancels the queued successor).
#
#   sbatch cases/drum_slurm.sh cases/drum_wet.in -var preset full
#
# Submit from the repository root (the job works in the submit folder).  Change the #SBATCH
# lines for your cluster; with 16 ranks the full preset takes about 11 h dry and 15 h wet
# (benchmarks/README.md, "Time to solution"), with a checkpoint every 0.04 revolution (~5 min).
# LIGGGHTS answers the time limit's SIGTERM by writing restart_forced_liggghts_<step>.data into
# the working folder; the chain does not use it (it resumes from checkpoints.txt), delete it.
# Environment: LIGGGHTS_BIN (default build/liggghts), MPIRUN (default "srun" inside Slurm).
#SBATCH --job-name=drum
#SBATCH --ntasks=16
#SBATCH --time=24:00:00
#SBATCH --output=drum-%j.out
set -eu
cd "${SLURM_SUBMIT_DIR:-.}"
here="$(cd "$(dirname "$0")" && pwd)"
# inside a batch job $0 is Slurm's copy of this script: use the repository's for the successor
self="cases/drum_slurm.sh"
[ -f "$self" ] || self="$0"
np="${SLURM_NTASKS:-1}"

# the run folder's state, through the chain's own derivation (--once on a finished run exits 0)
if sh "$here/drum_chain.sh" --status "$@" | grep -q '^finished$'; then
  echo "drum_slurm.sh: run finished, chain ends"; exit 0
fi
# queue the successor first: it starts when this job ends, however it ends
next=""
if [ -n "${SLURM_JOB_ID:-}" ] && command -v sbatch >/dev/null 2>&1; then
  next="$(sbatch --parsable --dependency="afterany:$SLURM_JOB_ID" "$self" "$@")"
  echo "drum_slurm.sh: job $SLURM_JOB_ID, successor $next queued"
fi
rc=0
MPIRUN="${MPIRUN:-srun}" sh "$here/drum_chain.sh" --once --np "$np" "$@" || rc=$?
if [ "$rc" -eq 0 ] && [ -n "$next" ]; then
  # drum_chain.sh --once exits 0 only when the run is finished
  scancel "$next" && echo "drum_slurm.sh: run finished, successor $next cancelled"
fi
exit "$rc"
