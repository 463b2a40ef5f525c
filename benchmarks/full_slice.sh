#!/bin/sh
# Real frames of the paper's full drum for `benchmarks/run.py --groups fullpost`: a short
# rotation slice of the full dry case from its settled state, written at a high output rate
# by the case itself (cases/include/outputs.in: gzip particle dumps, scheduled pair dumps).
#
#   benchmarks/full_slice.sh SETTLED_RUN OUT [STEP0] [STEPS] [EVERY]
#
# SETTLED_RUN: a folder with settled.restart and log.liggghts of
#   build/liggghts -in cases/drum_dry.in -var preset full -var revolutions 0 -var rundir DIR
# STEP0: the time step stored in settled.restart (default 0); STEPS rotation steps (default
# 150), a particle dump every EVERY steps (default 15), pair dumps at the 6th and the 10th
# output. OUT gets a resumable run folder (run.params, checkpoints.txt pointing at
# settled.restart) and the case resumes it to STEP0 + STEPS. Binary: $LIGGGHTS_BIN (default
# build/liggghts); run from the repository root.
set -eu
settled=$1 out=$2 step0=${3:-0} steps=${4:-150} every=${5:-15}
bin=${LIGGGHTS_BIN:-build/liggghts}
[ -f "$settled/settled.restart" ] || { echo "full_slice.sh: no $settled/settled.restart" >&2; exit 1; }
dt=$(sed -n 's/^drum: kn = .*, dt = \([^ ]*\) s,.*/\1/p' "$settled/log.liggghts" | tail -n 1)
[ -n "$dt" ] || { echo "full_slice.sh: no 'drum: kn = ..., dt = ...' line in $settled/log.liggghts" >&2; exit 1; }
# revolutions to STEP0 + STEPS, outputs every EVERY steps, pair dumps at two outputs, in the
# case's units (60 s per revolution at 1 rpm, D = 0.5 m)
set -- $(awk -v dt="$dt" -v s0="$step0" -v n="$steps" -v e="$every" 'BEGIN {
  first = (int(s0 / e) + 1) * e
  printf "%.17g %.17g %.17g,%.17g\n", (s0 + n) * dt / 60, e * dt / 60, (first + 5 * e) * dt, (first + 9 * e) * dt }')
revs=$1 out_rev=$2 pairs=$3
mkdir -p "$out"
ln -sf "$(cd "$settled" && pwd)/settled.restart" "$out/settled.restart"
printf 'checkpoint step %s revolutions 0 file settled.restart bytes %s\n' "$step0" \
  "$(wc -c < "$settled/settled.restart" | tr -d ' ')" > "$out/checkpoints.txt"
run() {
  "$bin" -in cases/drum_dry.in -var preset full -var rundir "$out" -var resume 1 \
    -var revolutions "$revs" -var out_every_rev "$out_rev" -var pair_times_s "$pairs"
}
# run.params: the case's own values for these settings (its refusal of a placeholder lists them)
for name in $(awk '/^shell sh .*drum_run.sh check/ { on = 1; next }
                  on { more = $0 ~ /&[ \t]*$/; sub(/&[ \t]*$/, ""); for (i = 1; i <= NF; i += 2) print $i
                       if (!more) on = 0 }' cases/include/run_folder.in); do
  echo "$name -"
done > "$out/run.params"
run 2>&1 | grep -o '[A-Za-z_]* (run -, now [^)]*)' | sed 's/ (run -, now / /; s/)$//' > "$out/run.params.new"
mv "$out/run.params.new" "$out/run.params"
run
