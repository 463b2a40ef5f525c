"""Group `commands`: how long a newcomer's two commands take. A fresh clone of the repository's
HEAD (git clone of the working copy's repository into a temporary folder), then `make test` in it
(the LIGGGHTS build, lint, ctest, pytest; each stage's time from the lines of cmake/timed.sh),
then `make demo` in the same clone (binary built: the demo drum dry and wet, the report).
Debian packages are those of the machine (make deps finds them installed); the venv and the
LIGGGHTS build are the clone's own.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from . import report
from .config import Config
from .liggghts import REPO, mpi_env
from .report import Row

GROUP = "commands"
SCENE = "fresh clone of HEAD"
_STAGE = re.compile(r"^make: (\w[\w-]*) took (\d+) s", re.M)


def _timed(cmd: list[str], cwd: Path, log: Path, timeout: float) -> tuple[float, str]:
    """Wall seconds of cmd and its output (also written to log); raises on failure."""
    t0 = time.perf_counter()
    proc = subprocess.run(
        cmd,
        cwd=cwd,
        env=mpi_env(),
        capture_output=True,
        text=True,
        errors="replace",
        timeout=timeout,
    )
    seconds = time.perf_counter() - t0
    log.write_text(proc.stdout + proc.stderr)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed (exit {proc.returncode}), log {log}")
    return seconds, proc.stdout


def group(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    work.mkdir(parents=True, exist_ok=True)
    rows: list[Row] = []
    head = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True
    ).stdout.strip()
    tmp = Path(tempfile.mkdtemp(prefix="wetpack-clone-"))
    try:
        clone = tmp / "repo"
        subprocess.run(["git", "clone", "-q", str(REPO), str(clone)], check=True)
        seconds, out = _timed(["make", "test"], clone, work / "make_test.log", 3600)
        stages = {m.group(1): int(m.group(2)) for m in _STAGE.finditer(out)}
        passed = re.search(r"(\d+) passed", out)
        rows.append(
            report.row(
                GROUP,
                SCENE,
                "make test",
                seconds / 60,
                "min",
                f"commit {head}; "
                + ", ".join(f"{k} {v} s" for k, v in stages.items())
                + (f"; pytest {passed.group(1)} passed" if passed else ""),
            )
        )
        raw[f"{GROUP}/make_test_stages_s"] = stages
        seconds, _ = _timed(["make", "demo"], clone, work / "make_demo.log", 3600)
        rows.append(
            report.row(
                GROUP,
                SCENE,
                "make demo",
                seconds / 60,
                "min",
                f"commit {head}; binary built: the demo drum dry and wet, 3 revolutions, and "
                "drumpost report",
            )
        )
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return rows
