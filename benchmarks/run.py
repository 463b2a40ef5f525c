#!/usr/bin/env python3
"""Benchmarks of the pack's contact models side by side with stock LIGGGHTS 3.8.0 models.

Every speed figure is a ratio measured in one invocation: same binary (build/liggghts, which
holds both the pack's and the stock models), same start state, same steps, variants interleaved
(see benchkit/measure.py), min and median; plus instruction counts of the timed loop with
valgrind --tool=callgrind (noise-free). Groups:

  models    wall time: dry lsd vs stock hooke/stiffness+history+epsd2, liquid_bridge vs stock
            easo/capillary/viscous, wet vs dry; on the settled bidisperse bed and the demo drum
  callgrind instructions per step of the same variants (bed, demo drum) + top functions
  mpi       1 -> 2 MPI ranks, processor grid "* 1 1" (thin drum: never cut along the axis y)
            and "1 1 *"; demo drum and bed (LIGGGHTS-PUBLIC 3.8.0 has no fix balance / balance)
  mpiwork   the same 1 -> 2 rank runs under callgrind: instructions of each rank outside the
            MPI library ("work") give the speedup on dedicated cores, free of the machine's load
  tune      neighbour skin, neighbour style bin/multi, bin size, atom sorting (demo drum, lsd)
  full      the paper's full drum (104,453 beads) from the case's own settled state
            (--full-from): time per step and per bead-step on 1 and 2 ranks, pack vs stock,
            dry and wet, primitive vs mesh walls; the case's fill + settle time
  fullcg    instructions by function (pair loop, walls, neighbour lists, move/mesh, ...) over
            a few steps of the full drum (callgrind)
  fullpost  drumpost on real full-drum frames (--frames-from, a rotation slice of the full
            case): CPU seconds per particle frame (read + S) and pair frame (read + force
            network statistics), the drumpost commands on the slice, a full run's frames in
            total, and the disk use of a full case (gzip frame sizes x the case's schedule)
  fullmpi   the full drum on 1 and 2 ranks, dry and wet, interleaved (1, 2, 1, 2, ...): wall
            time per rotating step, speedup, LIGGGHTS' timing breakdown (--full-from)
  fullmpiwork  per-rank instructions (callgrind) of the full drum on 1, 2 and 4 ranks against
            the work model of the scaling group (each rank's share, imbalance, ghost cost)
  scaling   work model for 2..128 ranks from the full-drum state (load imbalance of equal
            and of balanced slabs and x-z grids, ghost layers) and the 1-rank time per step
  lammps    the pack beside LAMMPS (Debian's lammps, GRANULAR) on the full drum's state with the
            walls at rest: pair gran/hooke/history and pair granular (hooke, linear_history,
            rolling sds, twisting marshall) against the pack's loop and LIGGGHTS' generic one,
            wall time (interleaved) and instructions per bead-step (benchkit/peer.py)
  commands  a fresh clone's `make test` and then `make demo`: wall minutes, and each stage of
            make test (benchkit/commands.py; about 15 min)
  tts       time to solution of a full case (no simulation): steps and hours on 16 and 64
            cores at the cases' default and at the setting the dtkn60 ensemble study chooses,
            from the fullmpi and scaling rows (benchkit/tts.py)

Each group is a function of a module of benchkit/ (models: models, callgrind, tune; mpi: mpi,
mpiwork; fulldrum: full, fullcg; fullmpi: fullmpi, fullmpiwork; fullpost; peer: lammps;
commands; scaling; tts) that returns its rows and adds its raw data to results.json's `raw`;
RUNNERS below maps the group names to them, and main() collects the rows in the order of
GROUPS. Running a subset (--groups) keeps the other groups' rows of an existing results.json;
tts is computed from the rows collected before it (kept or of this invocation), passed in.

Results: <out>/results.csv, results.json, table.txt (default out = benchmarks/results);
benchmark states are cached in <out>/state. `--quick` is a seconds-long smoke version (tiny
bed, few steps) for CI.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import os
import platform
import shutil
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Callable, Sequence

from benchkit import (  # noqa: E402
    commands,
    fulldrum,
    fullmpi,
    fullpost,
    peer,
    report,
    scaling,
    tts,
)
from benchkit.config import QUICK, SEED_T, Config  # noqa: E402
from benchkit.liggghts import REPO, liggghts_binary  # noqa: E402
from benchkit.models import group_callgrind, group_models, group_tune  # noqa: E402
from benchkit.mpi import group_mpi, group_mpiwork  # noqa: E402
from benchkit.report import Row  # noqa: E402

from studies.config import load_study  # noqa: E402
from studies.paths import RESULTS as STUDY_RESULTS  # noqa: E402

GROUPS = (
    "models",
    "callgrind",
    "mpi",
    "mpiwork",
    "tune",
    "full",
    "fullcg",
    "fullmpi",
    "fullmpiwork",
    "scaling",
    "fullpost",
    "lammps",
    "commands",
    "tts",
)


def group_full(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    return fulldrum.group(cfg, cache, work, raw, cfg.full_from)


def group_fullcg(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    return fulldrum.breakdown(cfg, cache, work, raw, cfg.full_from)


def group_fullpost(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    return fullpost.group(cfg, work / "fullpost", raw, cfg.frames_from)


def group_commands(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    return commands.group(cfg, cache, work / "commands", raw)


def group_lammps(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    return peer.group(cfg, cache, work, raw, cfg.full_from)


def group_fullmpi(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    return fullmpi.speedup(cfg, cache, work, raw, cfg.full_from)


def group_fullmpiwork(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    return fullmpi.rank_work(cfg, cache, work, raw, cfg.full_from)


def group_scaling(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    """Paper estimate for more ranks, from the full-drum state and the measured 1-rank slice
    (raw["full"]: of this invocation or of the previous results.json in the same folder)."""
    if skip := fulldrum.skipped("scaling", cfg.full_from):
        return skip
    state = fulldrum.case_state(cache, cfg.full_from)
    full = raw.get("full") or {}
    s1 = full.get("lsd_dry_np1") if isinstance(full, dict) else None
    t1 = s1["loop_min"] / s1["steps"] if s1 and s1.get("loop_min") else None
    dt_case = tts.case_dt(steps_per_tc=fulldrum.MEASURED_STEPS_PER_TC)
    return _paper_scaling(state, t1, dt_case, raw)


def group_tts(cfg: Config, cache: Path, work: Path, raw: dict, earlier: Sequence[Row]) -> list[Row]:
    """Time to solution of a full case at the cases' default and at the setting the dtkn60
    ensemble study chooses (no simulation): from the fullmpi and scaling rows among `earlier`,
    the rows collected before this group (kept from the previous results.json or produced
    earlier in this invocation)."""
    study = load_study("dtkn60")
    return tts.result_rows(earlier, STUDY_RESULTS / study.name, study)


# grids for the paper estimate: slabs along x, and x-z grids (never cut along the axis y)
PAPER_GRIDS = [
    (2, 1, 1),
    (4, 1, 1),
    (8, 1, 1),
    (16, 1, 1),
    (32, 1, 1),
    (64, 1, 1),
    (2, 1, 2),
    (4, 1, 2),
    (8, 1, 2),
    (8, 1, 4),
    (16, 1, 4),
    (32, 1, 2),
    (8, 1, 8),
    (16, 1, 8),
]
BISECTION_RANKS = [16, 64, 128]


def _paper_scaling(state: Path, t1: float | None, dt_case: float, raw: dict) -> list[Row]:
    rows: list[Row] = []
    x, r, box = scaling.read_state(state)
    # the paper's start (flat, small left / large right) and a mixed bed inclined by a dynamic
    # angle of repose of 30 deg (the rotating state)
    for label, mixed, tilt, bal in (
        ("paper's start, segregated, flat", False, 0.0, False),
        ("mixed bed, inclined 30 deg", True, 30.0, False),
        ("paper's start, fix balance/slab", False, 0.0, True),
        ("mixed bed, inclined 30 deg, fix balance/slab", True, 30.0, True),
    ):
        est = scaling.estimate(
            x,
            r,
            box,
            PAPER_GRIDS,
            c_ghost=scaling.C_GHOST,
            mixed=mixed,
            tilt_deg=tilt,
            balanced=bal,
        )
        names = [f"{e.ranks} ranks grid {' '.join(map(str, e.grid))}" for e in est]
        if bal:  # a non-tensor decomposition for comparison (not in LIGGGHTS 3.8.0)
            rcb = scaling.estimate_bisection(
                x, r, BISECTION_RANKS, c_ghost=scaling.C_GHOST, mixed=mixed, tilt_deg=tilt
            )
            est += rcb
            names += [f"{e.ranks} ranks bisection (not in 3.8.0)" for e in rcb]
        raw[f"scaling/paper/{label}"] = [e.__dict__ for e in est]
        for e, name in zip(est, names):
            hours = (t1 * SEED_T / dt_case / (e.ranks * e.efficiency) / 3600.0) if t1 else None
            rows.append(
                report.row(
                    "scaling",
                    f"full drum, {label} (paper)",
                    name,
                    e.efficiency,
                    "eff",
                    f"imbalance {e.imbalance:.2f}, "
                    f"ghosts/local {e.ghosts_max:.0f}/{e.local_max:.0f}; "
                    + (f"360 s at cases' dt: {hours:.1f} h" if hours else "no 1-rank time"),
                )
            )
    return rows


def machine() -> dict[str, object]:
    cpu = ""
    with contextlib.suppress(OSError, StopIteration), open("/proc/cpuinfo") as fh:
        cpu = next(ln.split(":", 1)[1].strip() for ln in fh if ln.startswith("model name"))
    git = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True
    ).stdout.strip()
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "loadavg_start": os.getloadavg(),
        "kernel": platform.release(),
        "python": platform.python_version(),
        "binary": str(liggghts_binary()),
        "git": git,
        "utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
    }


# A group runner: (settings, state cache, work folder, results.json's raw data to add to, the
# rows collected before the group) -> the group's rows.
Runner = Callable[[Config, Path, Path, dict, Sequence[Row]], list[Row]]


def _measuring(group: Callable[[Config, Path, Path, dict], list[Row]]) -> Runner:
    """The runner of a group that reads no other group's rows."""
    return lambda cfg, cache, work, raw, earlier: group(cfg, cache, work, raw)


RUNNERS: dict[str, Runner] = {
    "models": _measuring(group_models),
    "callgrind": _measuring(group_callgrind),
    "mpi": _measuring(group_mpi),
    "mpiwork": _measuring(group_mpiwork),
    "tune": _measuring(group_tune),
    "full": _measuring(group_full),
    "fullcg": _measuring(group_fullcg),
    "fullmpi": _measuring(group_fullmpi),
    "fullmpiwork": _measuring(group_fullmpiwork),
    "scaling": _measuring(group_scaling),
    "fullpost": _measuring(group_fullpost),
    "lammps": _measuring(group_lammps),
    "commands": _measuring(group_commands),
    "tts": group_tts,  # reads the fullmpi and scaling rows collected before it
}


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--quick", action="store_true", help="seconds-long smoke version (tiny bed)")
    ap.add_argument(
        "--out",
        type=Path,
        default=REPO / "benchmarks" / "results",
        help="output folder for results.csv/json and table.txt (default: %(default)s)",
    )
    ap.add_argument(
        "--groups",
        default=None,
        help=f"comma-separated subset of {','.join(GROUPS)} (default: all; --quick: models,mpi)",
    )
    ap.add_argument("--reps", type=int, default=None, help="interleaved repetitions (models group)")
    ap.add_argument(
        "--full-from",
        type=Path,
        default=None,
        metavar="RUN_FOLDER",
        help="settled full-drum case run (its particles_0.dump) for the full, fullcg, "
        "fullmpi, fullmpiwork and scaling groups: " + fulldrum.CASE_COMMAND,
    )
    ap.add_argument(
        "--frames-from",
        type=Path,
        default=None,
        metavar="FOLDER",
        help="particle and pair dumps of a rotation slice of the full case for the "
        'fullpost group (docs/drum-cases.md "Outputs")',
    )
    ap.add_argument(
        "--markdown",
        action="store_true",
        help="only print the tables of <out>/results.json as Markdown (no runs)",
    )
    return ap


def _freeze_binary(work: Path) -> str:
    """One frozen copy of the binary for every run of this invocation (the shared build folder
    may be rebuilt meanwhile): "same binary" holds by construction. LIGGGHTS_BIN points at the
    copy; returns its sha256."""
    work.mkdir(parents=True, exist_ok=True)
    frozen = work / "liggghts"
    shutil.copy2(liggghts_binary(), frozen)
    os.environ["LIGGGHTS_BIN"] = str(frozen)
    return hashlib.sha256(frozen.read_bytes()).hexdigest()


def _keep_other_groups(previous: Path, groups: list[str], raw: dict) -> list[Row]:
    """A run of a subset of the groups keeps the other groups' rows (returned) and raw data
    (into raw) of `previous`."""
    old = json.loads(previous.read_text())
    for k, v in old.get("raw", {}).items():
        if k.split("/")[0] not in groups and k not in raw:
            raw[k] = v
    raw["invocations"] = [
        i for i in old.get("raw", {}).get("invocations", []) if set(i["groups"]) - set(groups)
    ]
    return [r for r in old.get("rows", []) if r["group"] not in groups]


def main(argv: list[str] | None = None) -> int:
    ap = _parser()
    args = ap.parse_args(argv)
    if args.markdown:
        data = json.loads((args.out / "results.json").read_text())
        print(report.markdown(data["rows"]), end="")
        return 0

    cfg = QUICK if args.quick else Config()
    if args.reps:
        cfg = replace(cfg, reps=args.reps, bed_reps=args.reps)
    if args.full_from:
        cfg = replace(cfg, full_from=args.full_from.resolve())
    if args.frames_from:
        cfg = replace(cfg, frames_from=args.frames_from.resolve())
    groups = (
        args.groups.split(",")
        if args.groups
        else (["models", "mpi"] if args.quick else list(GROUPS))
    )
    bad = [g for g in groups if g not in GROUPS]
    if bad:
        ap.error(f"unknown group(s) {bad}; allowed: {', '.join(GROUPS)}")
    if not liggghts_binary().exists():
        ap.error(f"{liggghts_binary()} not found: run `make build` (or set LIGGGHTS_BIN)")

    out = args.out.resolve()
    cache = out / "state"
    work = out / "work"
    cache.mkdir(parents=True, exist_ok=True)
    for g in groups:  # fresh work folders for the groups run now
        if (work / g).exists():
            shutil.rmtree(work / g)
    binary_sha = _freeze_binary(work)
    raw: dict[str, object] = {
        "machine": {**machine(), "binary_sha256": binary_sha},
        "config": cfg.__dict__,
        "groups": groups,
        "command": " ".join(
            [Path(sys.argv[0]).name] + (argv if argv is not None else sys.argv[1:])
        ),
    }
    previous = out / "results.json"
    rows: list[Row] = []
    if args.groups and previous.exists():
        rows += _keep_other_groups(previous, groups, raw)
    raw.setdefault("invocations", []).append(
        {"machine": raw["machine"], "groups": groups, "command": raw["command"]}
    )
    for g in [g for g in GROUPS if g in groups]:
        t0 = time.time()
        rows += RUNNERS[g](cfg, cache, work, raw, tuple(rows))
        raw[f"seconds/{g}"] = time.time() - t0
        report.write(out, rows, raw)  # keep partial results
    raw["machine"]["loadavg_end"] = os.getloadavg()
    report.write(out, rows, raw)
    print(report.table(rows))
    print(f"\nwritten: {out / 'results.csv'}, {out / 'results.json'}, {out / 'table.txt'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
