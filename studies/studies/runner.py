"""Run the pending members of a study one at a time: resumable, logged, one runner per study."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import time
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Callable

from drumpost.atomic import write_text_atomic

from . import attempts, keep
from .casevars import index_value
from .choice import cost
from .config import Member, Study
from .member import (
    RESULT_FILES,
    Frozen,
    case_setting,
    command,
    overlaps,
    parse_run_log,
    read_result,
    rotation_progress,
    run_liggghts,
    sha256,
    steps_per_revolution,
    summary,
    write_segregation_csv,
    write_thermo_csv,
)


class StudyError(RuntimeError):
    """The study cannot run as asked (frozen binary missing, another runner active, ...)."""


@dataclass
class Paths:
    runs: Path  # runs/ensemble/<study>
    results: Path  # studies/results/<study>

    def rundir(self, m: Member) -> Path:
        return self.runs / m.name

    def resdir(self, m: Member) -> Path:
        return self.results / m.name


class Log:
    """Progress lines with a UTC time stamp, to stdout and appended to <runs>/ensemble.log."""

    def __init__(self, path: Path | None):
        self.path = path

    def __call__(self, msg: str) -> None:
        line = f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M:%S}Z {msg}"
        print(line, flush=True)
        if self.path:
            with open(self.path, "a") as fh:
                fh.write(line + "\n")


def resolve_frozen(
    study: Study,
    case: str,
    frozen_root: Path,
    binary: Path | None = None,
    casedir: Path | None = None,
) -> Frozen:
    """The frozen tree <root>/study-<sha>/cases and binary <root>/bin/liggghts-<sha> of the
    study's case, or explicit --binary/--casedir (then the commit is that tree's HEAD)."""
    explicit = bool(binary or casedir)
    if explicit:
        if not (binary and casedir):
            raise StudyError("--binary and --casedir go together (a binary with its case files)")
        head = (
            subprocess.run(
                ["git", "-C", str(casedir), "rev-parse", "--short=7", "HEAD"],
                capture_output=True,
                text=True,
            ).stdout.strip()
            or "unknown"
        )
        dirty = subprocess.run(
            ["git", "-C", str(casedir), "status", "--porcelain", "--", "."],
            capture_output=True,
            text=True,
        ).stdout.strip()
        commit = head + ("-dirty" if dirty else "")
    else:
        commit = study.frozen.get(case, "")
        if not commit:
            raise StudyError(
                f'study {study.name}: no frozen commit for case {case} (frozen.{case} = "" '
                "in the config; make one with `studies freeze SHA`)"
            )
        casedir = frozen_root / f"study-{commit}" / "cases"
        binary = frozen_root / "bin" / f"liggghts-{commit}"
    for p, what in ((binary, "binary"), (casedir / f"drum_{case}.in", "case file")):
        if not p.exists():
            raise StudyError(f"frozen {what} {p} not found (studies freeze --help)")
    _check_vars(study, casedir)
    root = None if explicit else frozen_root.resolve()
    return Frozen(commit, casedir.resolve(), binary.resolve(), sha256(binary), root)


def _check_vars(study: Study, casedir: Path) -> None:
    """Every name of the study's `vars` is an index variable of these case files: LIGGGHTS
    would silently ignore a -var the case never reads."""
    text = "\n".join(
        f.read_text(errors="replace")
        for f in [*casedir.glob("*.in"), *casedir.glob("include/*.in")]
    )
    unknown = [n for n in study.vars if index_value(text, n) is None]
    if unknown:
        raise StudyError(
            f"study {study.name}: vars {', '.join(unknown)} are not variables of the case files "
            f"in {casedir} (no 'variable NAME index' line): the run would ignore them"
        )


def acquire_lock(runs: Path, cases: list[str]) -> list[Path]:
    """<runs>/runner-<case>.pid for each case this runner runs; refuses while a recorded runner
    of one of these cases is alive (a dry and a wet runner of one study may run side by side)."""
    locks = [runs / f"runner-{case}.pid" for case in cases]
    for lock in locks:
        if not lock.exists():
            continue
        try:
            pid = int(lock.read_text().split()[0])
            os.kill(pid, 0)
        except (ValueError, ProcessLookupError, IndexError):
            continue
        raise StudyError(
            f"another runner of this study's {lock.stem.split('-', 1)[1]} members is active "
            f"(pid {pid}, {lock}); at most one runs per case"
        )
    for lock in locks:
        lock.write_text(f"{os.getpid()}\n")
    return locks


def _collect(
    m: Member,
    study: Study,
    frozen: Frozen,
    rundir: Path,
    resdir: Path,
    wall: float,
    cpu: float,
    cmd: list[str],
) -> dict:
    info = parse_run_log((rundir / "log.liggghts").read_text(errors="replace"))
    resdir.mkdir(parents=True, exist_ok=True)
    seg = write_segregation_csv(
        rundir, resdir / "S.csv", study.cell, frozen.casedir.parent / "postprocess"
    )
    th = write_thermo_csv(rundir / "log.liggghts", resdir / "thermo.csv")
    ov_mean, ov_max = overlaps(rundir) if m.case == "dry" else (math.nan, math.nan)
    s = m.setting
    steps_per_tc, kn_seed = case_setting(m, study, frozen)
    kn, dt, t_c = info["kn"]
    res = {
        "member": m.name,
        "study": study.name,
        "case": m.case,
        "setting": s.name,
        "dt_over_tcrit": s.fraction,
        "kn_factor": s.kn_factor,
        "seed_index": m.seed_index,
        "seed_small": m.seeds[0],
        "seed_large": m.seeds[1],
        "steps_per_tc": steps_per_tc,
        "kn_seed": kn_seed,
        "kn": kn,
        "dt": dt,
        "t_contact": t_c,
        "check_dt_over_tcrit": info.get("check_dt", math.nan) / info.get("check_t_crit", math.nan),
        "check_element": info.get("check_element", ""),
        "check_line": info.get("check_line", ""),
        "D": study.D,
        "preset": study.preset,
        "revolutions": study.revolutions,
        "vars": study.vars,
        "N_small": int(info["counts"][1]),
        "N_large": int(info["counts"][2]),
        "phi_reached": info.get("phi_reached"),
        "fill_reached": info.get("fill_reached"),
        "atoms": info.get("atoms"),
        "rotation_steps": info.get("rotation_steps"),
        "rotation_wall_s": info.get("rotation_wall_s"),
        "loop_wall_s": info["loop_wall_s"],
        "wall_s": wall,
        "cpu_s": cpu,
        **seg,
        **th,
        "overlap_mean_rel": ov_mean,
        "overlap_max_rel": ov_max,
        "commit": frozen.commit,
        "binary": frozen.portable(str(frozen.binary)),
        "binary_sha256": frozen.binary_sha256,
        "casedir": frozen.portable(str(frozen.casedir)),
        "drumpost": frozen.portable(str(frozen.casedir.parent / "postprocess")),
        "command": [frozen.portable(c) for c in cmd],
        "host": os.uname().nodename,
        "finished_utc": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "files": {f: sha256(resdir / f) for f in RESULT_FILES},
        "status": "complete",
    }
    return res


def write_json_atomic(path: Path, obj: dict) -> None:
    write_text_atomic(path, json.dumps(obj, indent=1, sort_keys=True, default=_json_default) + "\n")


def _json_default(x):
    return float(x) if hasattr(x, "__float__") else str(x)


def run_member(
    m: Member, study: Study, frozen: Frozen, paths: Paths, nice: int, log: Log, tick_s: float = 60.0
) -> dict:
    """Run (or resume) one member and write its member.json; a LIGGGHTS run that finished
    earlier is only collected."""
    rundir, resdir = paths.rundir(m), paths.resdir(m)
    if resdir.exists():
        shutil.rmtree(resdir)
    cmd = command(m, study, frozen, rundir, nice)
    ran = _finished_run(rundir, frozen)
    if ran is not None:
        log(f"{m.name}: LIGGGHTS run finished earlier ({rundir / 'run.json'}); collecting it")
        times = (ran["wall_s"], ran["cpu_s"], ran["command"])
        res = _collect(m, study, frozen, rundir, resdir, *times)
        res["attempts"] = ran.get("attempts", 1)
        write_json_atomic(resdir / "member.json", res)
        return res
    prior, step = _prepare_rundir(m, rundir, frozen, log)
    if step is not None:
        cmd = [*cmd, "-var", "resume", "1"]
    screen = paths.runs / f"{m.name}.screen.txt"
    tick = _progress(m, study, frozen, (rundir, resdir), screen, prior, log, step is not None)
    rc, wall, cpu = run_liggghts(cmd, paths.runs, screen, tick, tick_s)
    if rundir.exists():
        attempts.record(rundir, prior, wall, cpu, frozen.binary_sha256)
    wall += sum(a["wall_s"] for a in prior)
    cpu += sum(a["cpu_s"] for a in prior)
    if rc < 0:
        raise StudyError(
            f"{m.name}: LIGGGHTS killed by signal {-rc}; the runner stops (rerun to resume)"
        )
    if rc != 0:
        res = _failed(m, frozen, cmd, screen, rc, wall, cpu)
        resdir.mkdir(parents=True, exist_ok=True)
        write_json_atomic(resdir / "member.json", res)
        return res
    shutil.move(str(screen), rundir / "screen.txt")
    run = {"wall_s": wall, "cpu_s": cpu, "attempts": len(prior) + 1, "command": cmd}
    write_json_atomic(rundir / "run.json", run | {"binary_sha256": frozen.binary_sha256})
    res = _collect(m, study, frozen, rundir, resdir, wall, cpu, cmd)
    res["attempts"] = len(prior) + 1
    per_rev = steps_per_revolution(rundir / "screen.txt")
    if study.keep_frames and per_rev:
        keep.keep_frames(rundir, resdir / "frames", study.keep_frames, per_rev)
    keep.write_status(
        resdir, m, study, "complete", revolutions=study.revolutions, wall_s=wall, cpu_s=cpu
    )
    if any(a.get("from_log") for a in prior):
        res["cpu_note"] = (
            "an earlier attempt left no attempts.json: its time is the loop time of its "
            "finished chunks from log.liggghts (a lower bound)"
        )
    write_json_atomic(resdir / "member.json", res)
    return res


def _progress(
    m: Member,
    study: Study,
    frozen: Frozen,
    dirs: tuple[Path, Path],
    screen: Path,
    prior: list[dict],
    log: Log,
    resumed: bool,
) -> Callable[[float, float], None]:
    """The tick of a running member: records the attempt's times, logs the revolutions done (from
    the dumps this attempt wrote) with the member's ETA, and writes them to its results'
    status.json with the particle frames the study keeps (keep.py)."""
    rundir, resdir = dirs
    start: list[tuple[float, float]] = [] if resumed else [(0.0, 0.0)]
    started = time.time() - 1.0  # dumps of this attempt (1 s for the file times' resolution)

    def tick(elapsed: float, cpu_now: float) -> None:
        if rundir.exists():
            attempts.record(rundir, prior, elapsed, cpu_now, frozen.binary_sha256)
        so_far = {
            "wall_s": elapsed + sum(a["wall_s"] for a in prior),
            "cpu_s": cpu_now + sum(a["cpu_s"] for a in prior),
        }
        rev = rotation_progress(rundir, screen, started)
        if rev is None:
            log(f"{m.name}: filling/settling, {elapsed / 60:.1f} min")
            keep.write_status(resdir, m, study, "filling", **so_far)
            return
        if not start:  # a resumed attempt: its rate from the first dump it is seen at
            start.append((elapsed, rev))
        t0, rev0 = start[0]
        rate = (rev - rev0) / (elapsed - t0) if rev > rev0 else 0.0  # revolutions per s
        eta_s = (study.revolutions - rev) / rate if rate > 0 else math.nan
        left = "" if rate <= 0 else f", member ETA {eta_s / 60:.0f} min"
        log(
            f"{m.name}: rotation {rev:.3f}/{study.revolutions:g} rev (last dump), "
            f"{elapsed / 60:.1f} min{left}"
        )
        per_rev = steps_per_revolution(screen)
        if study.keep_frames and per_rev:
            keep.keep_frames(rundir, resdir / "frames", study.keep_frames, per_rev)
        keep.write_status(resdir, m, study, "rotating", revolutions=rev, eta_s=eta_s, **so_far)

    return tick


def _failed(
    m: Member, frozen: Frozen, cmd: list[str], screen: Path, rc: int, wall: float, cpu: float
) -> dict:
    """member.json of a run that stopped with an error: its first ERROR line."""
    text = screen.read_text(errors="replace")
    err = next((ln for ln in text.splitlines() if ln.startswith("ERROR")), f"exit status {rc}")
    return {
        "member": m.name,
        "status": "failed",
        "error": err[:300],
        "command": [frozen.portable(c) for c in cmd],
        "commit": frozen.commit,
        "binary_sha256": frozen.binary_sha256,
        "cpu_s": cpu,
        "wall_s": wall,
    }


def _prepare_rundir(
    m: Member, rundir: Path, frozen: Frozen, log: Log
) -> tuple[list[dict], int | None]:
    """An interrupted attempt's run folder: kept when it holds a complete checkpoint made with
    this binary (returns the earlier attempts and the checkpoint's step), else removed (returns
    [], None)."""
    if not rundir.exists():
        return [], None
    step = attempts.resume_step(rundir)
    other = attempts.binary_of(rundir) not in (None, frozen.binary_sha256)
    if step is None or other:
        if other:
            log(f"{m.name}: its unfinished attempt ran with another binary; starting again")
        log(f"{m.name}: removing the run folder of an unfinished attempt ({rundir})")
        shutil.rmtree(rundir)
        return [], None
    prior = attempts.earlier(rundir)
    log(
        f"{m.name}: resuming the unfinished attempt from its checkpoint at step {step} "
        f"({rundir}; {len(prior)} earlier attempt(s), "
        f"{sum(a['cpu_s'] for a in prior) / 60:.1f} CPU min)"
    )
    return prior, step


def _finished_run(rundir: Path, frozen: Frozen) -> dict | None:
    """run.json of a LIGGGHTS run that ended normally with this binary (written after its exit,
    before the result): its result can be collected again without running it again."""
    try:
        ran = json.loads((rundir / "run.json").read_text())
    except (OSError, ValueError):
        return None
    done = "drum: done" in (rundir / "log.liggghts").read_text(errors="replace")
    return ran if done and ran.get("binary_sha256") == frozen.binary_sha256 else None


def run_study(
    study: Study,
    members: list[Member],
    frozen_of: Callable[[str], Frozen],
    paths: Paths,
    nice: int,
    log: Log,
    after_member: Callable[[], None],
    tick_s: float = 60.0,
) -> int:
    """Run every unfinished member in order; returns the number run now."""
    pending = [m for m in members if read_result(paths.resdir(m)) is None]
    done0 = len(members) - len(pending)
    log(f"study {study.name}: {len(members)} members, {done0} finished, {len(pending)} to run")
    t0, ran = time.monotonic(), 0
    for m in pending:
        frozen = frozen_of(m.case)
        _check_same_build(m, frozen, members, paths)
        log(
            f"{m.name}: start (dt = {m.setting.fraction:g} t_crit, k_n x {m.setting.kn_factor:g}, "
            f"seeds {m.seeds[0]} {m.seeds[1]}, commit {frozen.commit})"
        )
        res = run_member(m, study, frozen, paths, nice, log, tick_s)
        ran += 1
        rate = ran / ((time.monotonic() - t0) / 3600.0)
        log(f"{m.name}: {summary(res)}")
        log(
            f"progress: {done0 + ran}/{len(members)} members finished, {rate:.2f} members/h "
            f"this session, ETA {eta(members, paths)}"
        )
        try:
            after_member()
        except Exception as e:  # noqa: BLE001 - a report failure must not stop the study
            log(f"WARNING: aggregates not rewritten after {m.name}: {type(e).__name__}: {e}")
    return ran


def cost_weight(m: Member) -> float:
    return cost(m.setting)


def eta(members: list[Member], paths: Paths) -> str:
    """Remaining wall time: the finished members' wall time per unit of cost_weight, times the
    cost_weight of the unfinished ones."""
    done = [(m, read_result(paths.resdir(m))) for m in members]
    fin = [(m, r) for m, r in done if r and r["status"] == "complete"]
    left = sum(cost_weight(m) for m, r in done if r is None)
    if not left:
        return "0 (all finished)"
    if not fin:
        return "unknown"
    per = sum(r["wall_s"] for _, r in fin) / sum(cost_weight(m) for m, _ in fin)
    return f"{left * per / 3600.0:.1f} h at the finished members' wall time per step"


def _check_same_build(m: Member, frozen: Frozen, members: list[Member], paths: Paths) -> None:
    """Members of one case must share one build: no mixing of binaries inside an ensemble."""
    for other in members:
        if other.case != m.case:
            continue
        res = read_result(paths.resdir(other))
        if res and res.get("binary_sha256") not in (None, frozen.binary_sha256):
            raise StudyError(
                f"{m.name}: finished member {other.name} ran with binary sha256 "
                f"{res['binary_sha256'][:12]}..., "
                f"this run would use {frozen.binary_sha256[:12]}...; "
                "an ensemble uses one binary per case (start a new study name instead)"
            )
