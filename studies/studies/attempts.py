"""A member's LIGGGHTS run across attempts: where an interrupted run can resume, and the wall and
CPU time every attempt has used.

An attempt that ends without a result (the runner stopped, the machine rebooted) leaves its run
folder. If the case wrote a complete rotation checkpoint there, the next attempt continues it
with `-var resume 1` (cases/drum_common.in; a resumed run's dumps equal the uninterrupted run's,
docs/drum-cases.md "Long runs"); otherwise the folder is removed and the member starts again.
`attempts.json` in the run folder keeps each attempt's wall and CPU seconds, rewritten at every
progress tick, so that a member's cost is the sum over its attempts even when an attempt was
killed without warning (at most one tick of it is then missing).
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

from drumpost.atomic import write_text_atomic

ATTEMPTS = "attempts.json"
_LOOP = re.compile(r"^Loop time of (\S+) on \d+ procs", re.M)
_CKPT = re.compile(r"^checkpoint step (\d+) revolutions \S+ file (\S+) bytes (\d+)\s*$")


def resume_step(rundir: Path) -> int | None:
    """Step of the newest complete checkpoint of an unfinished run in rundir (the case's rule:
    the newest `checkpoints.txt` line whose file exists with exactly the recorded size), or None
    when there is none or the run is finished."""
    try:
        lines = (rundir / "checkpoints.txt").read_text().splitlines()
    except OSError:
        return None
    if any(ln.startswith("finished") for ln in lines):
        return None
    for ln in reversed(lines):
        m = _CKPT.match(ln)
        if m and _has_size(rundir / m.group(2), int(m.group(3))):
            return int(m.group(1))
    return None


def _has_size(path: Path, size: int) -> bool:
    try:
        return path.stat().st_size == size
    except OSError:
        return False


def earlier(rundir: Path) -> list[dict]:
    """The wall and CPU seconds of the earlier attempts of the run in rundir. Without
    attempts.json (an attempt of a runner that did not write one) the earlier work is the sum
    of LIGGGHTS' loop times in its log.liggghts, marked `from_log` (a lower bound: setups and
    the interrupted chunk are not in it); [] when there is neither."""
    try:
        rows = json.loads((rundir / ATTEMPTS).read_text())["attempts"]
        return [
            {"wall_s": float(r["wall_s"]), "cpu_s": float(r["cpu_s"])}
            | ({"from_log": True} if r.get("from_log") else {})
            for r in rows
        ]
    except (OSError, ValueError, KeyError, TypeError):
        pass
    try:
        loops = _LOOP.findall((rundir / "log.liggghts").read_text(errors="replace"))
    except OSError:
        return []
    if not loops:
        return []
    total = sum(float(t) for t in loops)
    return [{"wall_s": total, "cpu_s": total, "from_log": True}]


def record(
    rundir: Path, prior: list[dict], wall_s: float, cpu_s: float, binary_sha256: str = ""
) -> None:
    """Rewrite attempts.json: the earlier attempts and the running one, and the binary that
    runs them (atomically)."""
    rows = [*prior, {"wall_s": wall_s, "cpu_s": cpu_s}]
    doc = {"binary_sha256": binary_sha256, "attempts": rows}
    write_text_atomic(rundir / ATTEMPTS, json.dumps(doc, indent=1) + "\n")


def binary_of(rundir: Path) -> str | None:
    """sha256 of the binary the earlier attempts ran with (attempts.json), None if unknown."""
    try:
        return json.loads((rundir / ATTEMPTS).read_text()).get("binary_sha256") or None
    except (OSError, ValueError, AttributeError):
        return None


def process_cpu_s(pid: int) -> float:
    """User + system CPU seconds a running process and its descendants (the ranks under mpirun)
    have used so far, the children they have reaped included (/proc/PID/stat); 0 if it is gone."""
    stats = {}
    for path in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = path.read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        # after the command name: ppid is field 4, utime .. cstime fields 14-17 (proc(5))
        stats[int(path.parent.name)] = (int(fields[1]), sum(int(f) for f in fields[11:15]))
    tree, total, grew = {pid}, 0, True
    while grew:
        grew = False
        for p, (ppid, _) in stats.items():
            if ppid in tree and p not in tree:
                tree.add(p)
                grew = True
    total = sum(stats[p][1] for p in tree if p in stats)
    return total / os.sysconf("SC_CLK_TCK")
