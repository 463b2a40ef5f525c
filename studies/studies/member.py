"""One ensemble member: run the drum case into its run folder, then write its small result.

Result folder <results>/<study>/<member>/ holds S.csv (drumpost segregation), thermo.csv (the
rotation phase's thermo: KE, rotational KE, contacts, bridges) and member.json (setting, seeds,
dt, steps, CPU time, overlaps, the frozen commit and the binary's sha256, the sha256 of the two
CSVs). member.json is written last, atomically: a member is finished iff it parses, says
"complete" or "failed" and the CSVs still have the recorded hashes. A run folder without a
finished result belongs to an interrupted attempt: the member resumes it from its newest complete
checkpoint, or removes it and runs again when there is none (attempts.py).
"""

from __future__ import annotations

import contextlib
import csv
import ctypes
import hashlib
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from drumpost.dumpio import iter_text_frames
from drumpost.runinfo import parse_log

from .attempts import process_cpu_s
from .casevars import case_float
from .config import Member, Study
from .paths import portable
from .timestep import steps_per_contact_time

D_SMALL = 0.002  # cases/drum_common.in d_small [m]: overlaps are given per d_small
RESULT_FILES = ("S.csv", "thermo.csv")
_LOOP = re.compile(r"Loop time of (\S+) on \d+ procs for (\d+) steps with (\d+) atoms")
_CHECK = re.compile(
    r"^check/timestep/lsd: dt = (\S+) s, critical step (\S+) s \((.*?)\), dt/t_crit"
)
_KN = re.compile(r"^drum: kn = (\S+) N/m, dt = (\S+) s, small-small contact time (\S+) s")
_COUNTS = re.compile(r"^drum: D = (\S+) m, L = \S+ m, N_small = (\d+), N_large = (\d+)")
_PHI = re.compile(r"^drum: reached packing fraction (\S+)")
_FILL = re.compile(r"^drum: reached fill fraction (\S+)")
_RESUMED = re.compile(r"^drum: resumed at step (\d+) of \d+", re.M)


@dataclass(frozen=True)
class Frozen:
    """The case files and the binary a study runs with."""

    commit: str
    casedir: Path
    binary: Path
    binary_sha256: str
    root: Path | None = None  # the --frozen-root the tree and binary are in (None: explicit)

    def portable(self, text: str) -> str:
        """`text` (a path, a command word) as results name it (paths.portable)."""
        return portable(text, self.root)


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def read_result(resdir: Path) -> dict | None:
    """member.json of a finished member (complete or failed), None if unfinished or damaged."""
    try:
        res = json.loads((resdir / "member.json").read_text())
    except (OSError, ValueError):
        return None
    if res.get("status") == "failed":
        return res
    if res.get("status") != "complete":
        return None
    for name, digest in res.get("files", {}).items():
        p = resdir / name
        if not p.is_file() or sha256(p) != digest:
            return None
    return res


def summary(res: dict) -> str:
    """One line about a finished member (status lists and the runner's log)."""
    if res["status"] != "complete":
        return f"FAILED ({res.get('error', '')})"
    return (
        f"complete: {res['wall_s'] / 60:.1f} min wall, {res['cpu_s'] / 60:.1f} min CPU, "
        f"{res['rotation_steps']} rotation steps, S last {res['S_last']:.4f}, "
        f"commit {res['commit']}"
    )


def case_setting(member: Member, study: Study, frozen: Frozen) -> tuple[float, float]:
    """(steps_per_tc, kn_seed) of the member's setting in the frozen case files: dt is the
    setting's fraction of t_crit at their restitution, k_n its factor times their kn_seed."""
    s = member.setting
    read = {k: case_float(k, study.preset, frozen.casedir) for k in ("restitution", "kn_seed")}
    return steps_per_contact_time(s.fraction, read["restitution"]), read["kn_seed"] * s.kn_factor


def command(member: Member, study: Study, frozen: Frozen, rundir: Path, nice: int) -> list[str]:
    steps_per_tc, kn_seed = case_setting(member, study, frozen)
    cmd = [] if nice == 0 else ["nice", "-n", str(nice)]
    cmd += mpirun(study.ranks)
    # -echo log: the commands go to the run's log.liggghts (not the screen), where drumpost reads
    # the pair dump's column layout (compute pair/gran/local keywords) from
    cmd += [
        str(frozen.binary),
        "-echo",
        "log",
        "-log",
        "none",
        "-in",
        str(frozen.casedir / f"drum_{member.case}.in"),
        "-var",
        "casedir",
        str(frozen.casedir),
        "-var",
        "preset",
        study.preset,
        "-var",
        "D",
        repr(study.D),
        "-var",
        "revolutions",
        repr(study.revolutions),
        "-var",
        "seed_small",
        str(member.seeds[0]),
        "-var",
        "seed_large",
        str(member.seeds[1]),
        "-var",
        "steps_per_tc",
        repr(steps_per_tc),
        "-var",
        "kn_seed",
        repr(kn_seed),
        "-var",
        "dt_check_warn",
        "yes",
        "-var",
        "rundir",
        str(rundir),
    ]
    for name, value in study.vars.items():
        cmd += ["-var", name, value]
    return cmd


def mpirun(ranks: int) -> list[str]:
    """The launcher of a member on `ranks` MPI ranks (none for one rank): Open MPI's mpirun, which
    refuses to run as root unless told (containers and CI run as root)."""
    if ranks == 1:
        return []
    root = ["--allow-run-as-root"] if os.geteuid() == 0 else []
    return ["mpirun", *root, "-np", str(ranks)]


def _die_with_parent() -> None:
    """Child side: SIGTERM when the runner dies (Linux prctl PR_SET_PDEATHSIG), so that a killed
    runner never leaves a LIGGGHTS process writing into a run folder."""
    with contextlib.suppress(OSError):
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)


def run_liggghts(
    cmd: list[str],
    cwd: Path,
    screen: Path,
    tick: Callable[[float, float], None],
    every_s: float = 60.0,
) -> tuple[int, float, float]:
    """Run cmd (stdout+stderr into `screen`), calling tick(wall s, CPU s so far) every
    `every_s`; returns (exit status, wall s, CPU s of the process: user + sys from wait4)."""
    t0 = time.monotonic()
    with open(screen, "w") as out:
        proc = subprocess.Popen(
            cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, preexec_fn=_die_with_parent
        )
    next_tick = t0 + every_s
    try:
        while True:
            pid, status, ru = os.wait4(proc.pid, os.WNOHANG)
            if pid == proc.pid:
                break
            if time.monotonic() >= next_tick:
                tick(time.monotonic() - t0, process_cpu_s(proc.pid))
                next_tick += every_s
            time.sleep(1.0)
    except BaseException:
        proc.terminate()  # the runner stops: so does its LIGGGHTS process
        os.waitpid(proc.pid, 0)
        raise
    proc.returncode = os.waitstatus_to_exitcode(status)
    return proc.returncode, time.monotonic() - t0, ru.ru_utime + ru.ru_stime


_NROT = re.compile(r"^drum: period T = \S+ s \(Froude \S+\), (\S+) revolutions = (\d+) steps", re.M)
_DUMP_STEP = re.compile(r"particles_(\d+)\.dump(\.gz)?$")


def steps_per_revolution(screen: Path) -> float | None:
    """Rotation steps per revolution from the case's period line (None before it is printed)."""
    try:
        m = _NROT.search(screen.read_text(errors="replace"))
    except OSError:
        return None
    return None if m is None else int(m.group(2)) / float(m.group(1))


def rotation_progress(rundir: Path, screen: Path, since: float = 0.0) -> float | None:
    """Revolutions reached by the rotation phase, from the last particle dump written at or
    after `since` (a time.time(); a resumed attempt rewrites the dumps of an interrupted one;
    the thermo log is block-buffered); None while filling and settling (no such dump yet)."""
    steps = [
        int(m.group(1))
        for p in rundir.glob("particles_*.dump*")
        if (m := _DUMP_STEP.search(p.name)) and p.stat().st_mtime >= since
    ]
    per_rev = steps_per_revolution(screen)
    if not steps or per_rev is None:
        return None
    return max(steps) / per_rev


def parse_run_log(text: str) -> dict:
    """What the result needs from log.liggghts (drum print lines, check line, loop times)."""
    out: dict = {"done": "drum: done" in text}
    lines = text.splitlines()
    for ln in lines:
        for key, rx, conv in (
            ("kn", _KN, float),
            ("counts", _COUNTS, str),
            ("phi_reached", _PHI, float),
            ("fill_reached", _FILL, float),
        ):
            m = rx.match(ln)
            if m:
                out[key] = (
                    [float(g) if key != "counts" else g for g in m.groups()]
                    if key in ("kn", "counts")
                    else conv(m.group(1))
                )
    checks = [ln for ln in lines if _CHECK.match(ln)]
    if checks:
        m = _CHECK.match(checks[-1])
        out["check_line"] = checks[-1]
        out["check_dt"], out["check_t_crit"] = float(m.group(1)), float(m.group(2))
        out["check_element"] = m.group(3)
    loops = _LOOP.findall(text)
    out["loop_wall_s"] = sum(float(t) for t, _, _ in loops)
    # the rotation runs in chunks (outputs, checkpoints), each chunk after its "drum: outputs"
    # line (cases/include/rotate.in): sum the loops from the first one on. A resumed run
    # appends to the log from its checkpoint's step on: the steps are that step plus the loops
    # after the last resume; the wall time counts every loop that ended (redone ones too).
    head, sep, rotation = text.partition("\ndrum: outputs every")
    rot = _LOOP.findall(rotation) if sep else []
    if rot:
        resumes = list(_RESUMED.finditer(rotation))
        last = rotation[resumes[-1].end() :] if resumes else rotation
        out["rotation_wall_s"] = sum(float(t) for t, _, _ in rot)
        out["rotation_steps"] = (int(resumes[-1].group(1)) if resumes else 0) + sum(
            int(n) for _, n, _ in _LOOP.findall(last)
        )
        out["atoms"] = int(rot[-1][2])
    return out


def overlaps(rundir: Path) -> tuple[float, float]:
    """Mean and max overlap / d_small of the touching pairs of all pair dumps (dry: column 19,
    delta, cases/include/lsd_wet0.in); NaN if the dumps carry no delta column (wet)."""
    total, count, largest = 0.0, 0, 0.0
    for f in sorted(rundir.glob("pairs_*.dump*")):  # text or gzip (dump_ext)
        for fr in iter_text_frames(f):
            if fr.n == 0:
                continue
            if fr.data.shape[1] != 19:
                return math.nan, math.nan
            d = fr.data[:, 18]
            d = d[d > 0.0]
            total, count = total + float(d.sum()), count + d.size
            largest = max(largest, float(d.max(initial=0.0)))
    if count == 0:
        return math.nan, math.nan
    return total / count / D_SMALL, largest / D_SMALL


def write_thermo_csv(log: Path, path: Path) -> dict:
    """The rotation phase's thermo (drumpost.runinfo.parse_log keeps the chain after the last
    reset_timestep) as CSV; returns its means."""
    th = parse_log(log).thermo
    cols = {
        "step": "Step",
        "time": "Time",
        "revolutions": "revs",
        "ke_trans": "KinEng",
        "ke_rot": "erot",
        "contacts": "contacts",
        "bridges": "bridges",
    }
    missing = [v for v in cols.values() if v not in th]
    if missing:
        raise RuntimeError(
            f"{log}: thermo columns {missing} missing (cases/drum_common.in thermo_style)"
        )
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for row in zip(*(th[v] for v in cols.values())):
            w.writerow([f"{x:.10g}" for x in row])
    ke = th["KinEng"] + th["erot"]
    return {
        "ke_mean_J": float(np.mean(ke)),
        "ke_max_J": float(np.max(ke)),
        "contacts_mean": float(np.mean(th["contacts"])),
        "bridges_mean": float(np.mean(th["bridges"])),
    }


_SCRIPT = re.compile(r'^drumpost\s*=\s*"([\w.]+):(\w+)"', re.M)


def drumpost_command(postprocess: Path) -> list[str]:
    """`drumpost` of the frozen tree (its postprocess/ folder on PYTHONPATH, entry point from its
    pyproject.toml), so that the S(t) of every member of a study comes from one version."""
    m = _SCRIPT.search((postprocess / "pyproject.toml").read_text())
    if m is None:
        raise RuntimeError(f"{postprocess / 'pyproject.toml'}: no drumpost entry point")
    code = (
        f"import sys; from {m.group(1)} import {m.group(2)}; sys.exit({m.group(2)}(sys.argv[1:]))"
    )
    return [sys.executable, "-c", code]


def write_segregation_csv(rundir: Path, path: Path, cell: float | None, postprocess: Path) -> dict:
    """S(t) with the frozen tree's `drumpost segregation` (geometry and time axis from the run's
    log, cells --cell)."""
    tmp = rundir / "S.csv"
    tmp.unlink(missing_ok=True)
    args = [
        "segregation",
        str(rundir),
        "--csv",
        str(tmp),
        "--cell",
        "auto" if cell is None else repr(cell),
        "--quiet",
        "--no-progress",
    ]
    env = dict(os.environ, PYTHONPATH=str(postprocess))
    proc = subprocess.run(
        drumpost_command(postprocess) + args, capture_output=True, text=True, env=env
    )
    if proc.returncode != 0:
        raise RuntimeError(
            f"drumpost segregation {rundir} failed: {(proc.stderr or proc.stdout)[-400:]}"
        )
    shutil.copyfile(tmp, path)
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    return {"frames": len(rows), "S_first": float(rows[0]["S"]), "S_last": float(rows[-1]["S"])}
