#!/bin/sh
# Run-folder bookkeeping of the drum cases, called by cases/drum_common.in through `shell`
# (LIGGGHTS 3.8.0 cannot test files or compare strings itself).  POSIX sh + awk.
#
#   drum_run.sh check OUT RUNDIR RESUME OVERWRITE NAME VALUE [NAME VALUE ...]
#       decide how the run may use RUNDIR and write the decision to OUT as LIGGGHTS commands:
#       start (fresh folder; RUNDIR created, run.params written), resume (variables ckpt_file,
#       ckpt_step of the newest complete checkpoint) or refuse (print the reason, quit).
#       The NAME VALUE pairs are the run's identity (written to / compared with run.params).
#   drum_run.sh require OUT FILE MESSAGE...
#       OUT gets a refusal printing MESSAGE unless FILE exists (then OUT is empty).
#   drum_run.sh walls OUT WALLS MODEL WET
#       OUT gets "variable walls_mesh equal 0|1" for WALLS = primitive|mesh, or a refusal for an
#       unknown WALLS and for primitive walls under stock wet models (easo/capillary/viscous
#       segfaults on a primitive wall in LIGGGHTS 3.8.0).
#   drum_run.sh mark RUNDIR STEP REVS FILE
#       append a checkpoint line to RUNDIR/checkpoints.txt once FILE (a complete restart) exists:
#         checkpoint step STEP revolutions REVS file NAME bytes SIZE
#   drum_run.sh finish RUNDIR STEP REVS
#       append "finished step STEP revolutions REVS" to RUNDIR/checkpoints.txt
#   drum_run.sh clock FILE NAME
#       write "variable NAME equal SECONDS" (wall clock) to FILE: the progress lines' chunk rate
#   drum_run.sh outputs OUT RUNDIR DUMP_EXT PAIR_TIMES OUT_EVERY_REV RPM_SEED N_OUT N_ROT
#       OUT gets the output schedule as LIGGGHTS variables (docs/drum-cases.md "Outputs"):
#       pair_mode 0 (no pair dump), 1 (every output) or 2 (the steps of PAIR_TIMES: pair_next =
#       the next of them after step, pair_now = 1 at one of them), pair_steps (their list), or
#       a refusal for a DUMP_EXT other than dump, dump.gz, a bad PAIR_TIMES, or a RUNDIR too
#       long for LIGGGHTS' gzip pipe.  PAIR_TIMES = all, none or comma-separated times in
#       seconds of the paper's drum (60 s / RPM_SEED per revolution), each rounded to the
#       nearest output step (a multiple of N_OUT = OUT_EVERY_REV revolutions); steps > N_ROT
#       are dropped.
#   drum_run.sh status RUNDIR
#       print one word: none (no run), finished, resumable (a complete checkpoint), started
#       (no complete checkpoint yet); used by the job chains (drum_chain.sh, drum_slurm.sh).
#
# Nothing in RUNDIR is changed unless the decision is start (or overwrite, which empties it).
set -u

ERR="drum: ERROR:"

# OUT gets written through a temporary file; its folder is created if missing.  A refusal
# removes OUT itself before it quits (nothing is left beside the run folder).
put() {  # $1 = OUT, stdin = content
  mkdir -p "$(dirname "$1")" 2>/dev/null
  cat > "$1.tmp" && mv -f "$1.tmp" "$1"
}

refuse() {  # $1 = OUT, rest = message (no double quotes, no dollar signs)
  out="$1"; shift
  msg=$(printf '%s' "$*" | tr -d '"$')
  printf 'print "%s %s"\nshell rm -f %s\nquit\n' "$ERR" "$msg" "$out" | put "$out"
  exit 0
}

# newest complete checkpoint of $1: prints "STEP FILE" or nothing.  A line counts when it is
# whole (7 fields ending in bytes SIZE) and its file exists with exactly SIZE bytes.
newest_checkpoint() {
  [ -f "$1/checkpoints.txt" ] || return 0
  awk '$1 == "checkpoint" && NF == 9 && $8 == "bytes" { print $3, $7, $9 }' "$1/checkpoints.txt" |
  while read -r step file size; do
    if [ -f "$1/$file" ] && [ "$(wc -c < "$1/$file" | tr -d ' ')" = "$size" ]; then
      echo "$step $file"
    fi
  done | tail -n 1
}

finished_line() {
  [ -f "$1/checkpoints.txt" ] && awk '$1 == "finished" && NF == 5' "$1/checkpoints.txt" | tail -n 1
}

status() {
  d="$1"
  if [ ! -f "$d/run.params" ]; then echo none
  elif [ -n "$(finished_line "$d")" ]; then echo finished
  elif [ -n "$(newest_checkpoint "$d")" ]; then echo resumable
  else echo started
  fi
}

write_params() {  # $1 = file, rest = NAME VALUE pairs
  f="$1"; shift
  : > "$f.tmp"
  while [ $# -ge 2 ]; do printf '%s %s\n' "$1" "$2" >> "$f.tmp"; shift 2; done
  mv -f "$f.tmp" "$f"
}

# names whose value differs between run.params ($1) and the NAME VALUE pairs of this command
# (numbers compared as numbers, so 0.1 and 0.10 agree); missing names count as different
changed_params() {
  f="$1"; shift
  new=$(while [ $# -ge 2 ]; do printf '%s %s\n' "$1" "$2"; shift 2; done)
  printf '%s\n' "$new" | awk -v old="$f" '
    BEGIN { while ((getline line < old) > 0) { split(line, w, " "); have[w[1]] = 1; val[w[1]] = w[2] } }
    function num(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
    { n = $1; v = $2
      if (!(n in have)) { printf "%s (not in run.params) ", n; next }
      if (num(v) && num(val[n])) { if (v + 0 != val[n] + 0) printf "%s (run %s, now %s) ", n, val[n], v }
      else if (v != val[n]) printf "%s (run %s, now %s) ", n, val[n], v }'
}

check() {
  out="$1" rundir="$2" resume="$3" overwrite="$4"; shift 4
  hint="use a new -var rundir DIR, -var overwrite 1 to replace it, or -var resume 1 to continue it"
  case "$rundir" in */) refuse "$out" "rundir $rundir ends with a slash: give the folder without it" ;; esac
  case "$resume$overwrite" in 00|01|10) ;; *)
    refuse "$out" "resume = $resume, overwrite = $overwrite: each must be 0 or 1, not both 1" ;; esac
  st=none
  [ -d "$rundir" ] && st=$(status "$rundir")
  if [ "$resume" = 1 ]; then
    [ -d "$rundir" ] || refuse "$out" "resume 1: run folder $rundir does not exist, nothing to resume"
    [ "$st" = none ] && refuse "$out" "resume 1: $rundir holds no drum run (no run.params), nothing to resume"
    changed=$(changed_params "$rundir/run.params" "$@")
    [ -n "$changed" ] && refuse "$out" "resume 1: parameters differ from the run in $rundir: $changed- resume with the run's values or start a new run (-var rundir DIR)"
    fin=$(finished_line "$rundir")
    [ -n "$fin" ] && refuse "$out" "resume 1: the run in $rundir is finished ($fin): nothing to resume"
    ck=$(newest_checkpoint "$rundir")
    [ -z "$ck" ] && refuse "$out" "resume 1: $rundir has no complete checkpoint yet (checkpoints.txt), nothing to resume: start it again with -var overwrite 1"
    set -- $ck
    printf 'variable rd_resume equal 1\nvariable ckpt_step equal %s\nvariable ckpt_file string %s\n' \
      "$1" "$rundir/$2" | put "$out"
    exit 0
  fi
  if [ -d "$rundir" ] && [ -n "$(ls -A "$rundir" 2>/dev/null)" ]; then
    if [ "$overwrite" = 1 ]; then
      [ -f "$rundir/run.params" ] || [ -f "$rundir/log.liggghts" ] ||
        refuse "$out" "overwrite 1: $rundir is not empty and is no drum run folder (no run.params or log.liggghts): not deleting it"
      rm -rf "$rundir" || refuse "$out" "overwrite 1: could not empty $rundir"
    else
      what="files of another run"
      [ -f "$rundir/run.params" ] && what="the run $(awk '$1=="case"||$1=="preset"{printf "%s ", $2}' "$rundir/run.params")($st)"
      refuse "$out" "run folder $rundir is not empty, it holds $what: $hint"
    fi
  fi
  mkdir -p "$rundir" 2>/dev/null || refuse "$out" "cannot create run folder $rundir"
  write_params "$rundir/run.params" "$@"
  printf 'variable rd_resume equal 0\nvariable ckpt_step equal 0\nvariable ckpt_file string none\n' |
    put "$out"
}

# LIGGGHTS 3.8.0 opens a gzip dump with sprintf(buf[128], "gzip -6 > %s", file): the file
# name (rundir + /particles_<step>.dump.gz) must stay under 117 characters
GZ_RUNDIR_MAX=80

outputs() {
  out="$1" rundir="$2" ext="$3" times="$4" every="$5" rpm="$6" n_out="$7" n_rot="$8"
  case "$ext" in
    dump) ;;
    dump.gz) [ "${#rundir}" -le "$GZ_RUNDIR_MAX" ] ||
      refuse "$out" "dump_ext = dump.gz with rundir $rundir (${#rundir} characters): LIGGGHTS 3.8.0 takes gzip dump paths of at most $GZ_RUNDIR_MAX characters of folder; use a shorter -var rundir or -var dump_ext dump" ;;
    *) refuse "$out" "dump_ext = $ext is unknown: allowed dump (text), dump.gz (gzip)" ;;
  esac
  case "$times" in
    all)  printf 'variable pair_mode equal 1\nvariable pair_now equal 0\nvariable pair_steps string all\n' | put "$out"; return ;;
    none) printf 'variable pair_mode equal 0\nvariable pair_now equal 0\nvariable pair_steps string none\n' | put "$out"; return ;;
  esac
  steps=$(printf '%s\n' "$times" | awk -F, -v every="$every" -v rpm="$rpm" -v n_out="$n_out" -v n_rot="$n_rot" '
    function num(s) { return s ~ /^[+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
    { for (i = 1; i <= NF; i++) {
        if (!num($i)) { isbad = 1; bad = $i; exit }
        k = int($i * rpm / 60.0 / every + 0.5); s = sprintf("%.0f", k * n_out)  # %.0f: mawk
        # the end of the rotation is not a whole number of output intervals: a time whose
        # nearest output lies just past the end (e.g. 360 s of 360 s) takes the last output
        if (s + 0 > n_rot + 0 && s - n_out / 2 <= n_rot + 0) s = sprintf("%.0f", int(n_rot / n_out) * n_out)
        if (s + 0 <= n_rot + 0 && !(s in seen)) { seen[s] = 1; list = list " " s }  # prints %d <= 2^31
      } }
    END { if (isbad) print "bad " bad; else print list }')
  case "$steps" in bad*)
    refuse "$out" "pair_times_s = $times: item '${steps#bad }' is not a time; allowed all, none or comma-separated times >= 0 in seconds of the 0.5 m drum at 1 rpm, e.g. 0,120,260" ;;
  esac
  steps=$(printf '%s\n' $steps | sort -n)
  if [ -z "$steps" ]; then
    printf 'variable pair_mode equal 0\nvariable pair_now equal 0\nvariable pair_steps string none\n' | put "$out"; return
  fi
  # next scheduled step after step: s1 + (s2 - s1)(step >= s1) + ... + (n_rot + 1 - sK)(step >= sK)
  printf '%s\n' $steps | awk -v last="$((n_rot + 1))" '
    { s[NR] = $1 }
    END { nx = sprintf("%.0f", s[1]); now = "0"; list = ""
          for (i = 1; i <= NR; i++) {
            d = (i < NR ? s[i + 1] : last) - s[i]
            nx = nx sprintf("+%.0f*(step>=%.0f)", d, s[i]); now = now sprintf("+(step==%.0f)", s[i])
            list = list (i > 1 ? " " : "") s[i] }
          printf "variable pair_mode equal 2\nvariable pair_next equal %s\n", nx
          printf "variable pair_now equal %s\nvariable pair_steps string \"%s\"\n", now, list }' | put "$out"
}

cmd="${1:-}"
[ $# -gt 0 ] && shift
case "$cmd" in
  check) check "$@" ;;
  require)
    out="$1" file="$2"; shift 2
    if [ -f "$file" ]; then put "$out" < /dev/null; else refuse "$out" "$*"; fi ;;
  walls)
    out="$1" walls="$2" model="$3" wet="$4"
    case "$walls" in
      mesh) printf 'variable walls_mesh equal 1\n' | put "$out" ;;
      primitive)
        [ "$model" = stock ] && [ "$wet" = 1 ] &&
          refuse "$out" "walls = primitive with model stock, wet: stock easo/capillary/viscous crashes on primitive walls in LIGGGHTS 3.8.0; use -var walls mesh"
        printf 'variable walls_mesh equal 0\n' | put "$out" ;;
      *) refuse "$out" "walls = $walls is unknown: allowed primitive (exact cylinder and end plates), mesh (the drum STL)" ;;
    esac ;;
  mark)
    rundir="$1" step="$2" revs="$3" file="$4"
    [ -f "$file" ] || { echo "drum_run.sh: $file missing, no checkpoint line" >&2; exit 1; }
    size=$(wc -c < "$file" | tr -d ' ')
    printf 'checkpoint step %s revolutions %s file %s bytes %s\n' "$step" "$revs" "$(basename "$file")" "$size" \
      >> "$rundir/checkpoints.txt" ;;
  finish) printf 'finished step %s revolutions %s\n' "$2" "$3" >> "$1/checkpoints.txt" ;;
  outputs) outputs "$@" ;;
  status) status "$1" ;;
  clock)  # FILE NAME: FILE = "variable NAME equal <wall-clock seconds>"
    printf 'variable %s equal %s\n' "$2" "$(date +%s.%N 2>/dev/null || date +%s)" > "$1" ;;
  *) sed -n '2,20p' "$0"; exit 2 ;;
esac
