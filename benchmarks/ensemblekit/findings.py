"""The paper's findings on the dry and wet ensembles of one setting of a study.

`drumpost report --group dry <members> --group wet <members> --cell <study cell>` decides the
paper's checks at 95 % on the ensembles (docs/postprocessing.md); its small outputs (the checks,
plateaus, per-member verdicts and patterns, force statistics, the S(t) figure and the summary)
are kept in benchmarks/results/ensemble/<study>/findings_<setting>/ and docs/findings.md shows
them (benchmarks/tables.py). Only finished members enter; the command says how many.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from .config import REPO, Setting, Study
from .member import read_result

_CLI = "import sys; from drumpost._cli import main; sys.exit(main())"
KEEP = (
    "checks.csv",
    "plateaus.csv",
    "members.csv",
    "pattern.csv",
    "force_stats.csv",
    "segregation.png",
    "summary.md",
)


def out_dir(results: Path, setting: Setting) -> Path:
    return results / f"findings_{setting.name}"


def finished_runs(study: Study, setting: Setting, case: str, results: Path, runs: Path) -> list:
    """Run folders of the finished members of (case, setting) that are still on disk."""
    out = []
    for m in study.members(case):
        if m.setting != setting or read_result(results / m.name) is None:
            continue
        if (runs / m.name / "log.liggghts").exists():
            out.append(runs / m.name)
    return out


def run(study: Study, setting: Setting, results: Path, runs: Path, min_members: int = 2) -> Path:
    """drumpost report over the dry and wet groups; returns the findings folder."""
    groups = {c: finished_runs(study, setting, c, results, runs) for c in ("dry", "wet")}
    short = [f"{c}: {len(g)}" for c, g in groups.items() if len(g) < min_members]
    if short:
        raise ValueError(
            f"findings of {study.name} {setting.name} need >= {min_members} finished members "
            f"with their run folders per case ({', '.join(short)})"
        )
    cell = "auto" if study.cell is None else f"{study.cell:g}"
    cmd = [sys.executable, "-c", _CLI, "report", "--no-progress", "--cell", cell]
    for case, folders in groups.items():
        cmd += ["--group", case, *map(str, folders)]
    dest = out_dir(results, setting)
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([*cmd, "-o", tmp, "--force"], check=True)
        dest.mkdir(parents=True, exist_ok=True)
        for name in KEEP:
            if (Path(tmp) / name).exists():
                shutil.copy2(Path(tmp) / name, dest / name)
    (dest / "command.txt").write_text(
        " ".join(["drumpost", *cmd[3:]]).replace(str(REPO) + "/", "") + "\n"
    )
    return dest
