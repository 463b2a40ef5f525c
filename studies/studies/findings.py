"""The paper's findings on the dry and wet ensembles of one setting of a study.

drumpost's report (`drumpost report --group dry <members> --group wet <members> --cell <study
cell>`) decides the paper's checks at 95 % on the ensembles (docs/postprocessing.md); its small
outputs (the checks, plateaus, per-member verdicts and patterns, force statistics, the S(t)
figure and the summary) are kept in studies/results/<study>/findings_<setting>/ and
docs/findings.md shows them (benchmarks/tables.py). Only finished members enter; the command
says how many. Paths in the kept files are relative to the repository, and the summary links
only to the files kept beside it.
"""

from __future__ import annotations

import re
import shlex
import shutil
import sys
import tempfile
import warnings
from pathlib import Path

from drumpost.atomic import write_text_atomic

from .config import REPO, Setting, Study
from .member import read_result

KEEP = (
    "checks.csv",
    "plateaus.csv",
    "members.csv",
    "pattern.csv",
    "force_stats.csv",
    "segregation.png",
    "summary.md",
)
# a Markdown link or image [text](target) whose target is a file name (no anchor, no folder)
_LINK = re.compile(r"(!?)\[([^\]]*)\]\(([^)#/\s]+)\)")
_MADE_BY = re.compile(r"^(Made by drumpost \S+: )`drumpost report .*`$", re.M)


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


def portable_summary(text: str, command: str, kept: set[str]) -> str:
    """drumpost's summary.md as committed: the command line without the temporary output
    folder, paths relative to the repository, links only to the files in `kept` (a figure or
    file that stays in the run's report folder is named without a link)."""
    text = _MADE_BY.sub(lambda m: f"{m.group(1)}`{command}`", text, count=1)
    text = text.replace(f"{REPO}/", "")

    def link(m: re.Match) -> str:
        if m.group(3) in kept:
            return m.group(0)
        return f"*{m.group(3)}: not kept with the findings*" if m.group(1) else m.group(2)

    return _LINK.sub(link, text)


def _report(argv: list[str], command: str) -> None:
    """drumpost's report command, called as a function (its options parsed by drumpost)."""
    from drumpost._cli import build_parser
    from drumpost.errors import DrumpostError

    args = build_parser().parse_args(argv)
    args.command_line = command

    def show(message, category, filename, lineno, file=None, line=None) -> None:
        print(f"drumpost report: warning: {message}", file=sys.stderr)

    with warnings.catch_warnings():
        warnings.showwarning = show
        try:
            status = int(args.func(args) or 0)
        except DrumpostError as e:
            raise ValueError(f"drumpost report: {e}") from None
    if status != 0:
        raise ValueError(f"drumpost report: exit status {status}")


def run(study: Study, setting: Setting, results: Path, runs: Path, min_members: int = 2) -> Path:
    """drumpost report over the groups of the study's cases (dry and wet, or one of them);
    returns the findings folder."""
    groups = {c: finished_runs(study, setting, c, results, runs) for c in study.cases}
    short = [f"{c}: {len(g)}" for c, g in groups.items() if len(g) < min_members]
    if short:
        raise ValueError(
            f"findings of {study.name} {setting.name} need >= {min_members} finished members "
            f"with their run folders per case ({', '.join(short)})"
        )
    cell = "auto" if study.cell is None else f"{study.cell:g}"
    argv = ["report", "--no-progress", "--cell", cell]
    for case, folders in groups.items():
        argv += ["--group", case, *map(str, folders)]
    command = shlex.join(["drumpost", *argv]).replace(f"{REPO}/", "")
    dest = out_dir(results, setting)
    with tempfile.TemporaryDirectory() as tmp:
        _report([*argv, "-o", tmp, "--force"], command)
        dest.mkdir(parents=True, exist_ok=True)
        kept = {name for name in KEEP if (Path(tmp) / name).exists()}
        for name in sorted(kept - {"summary.md"}):
            shutil.copy2(Path(tmp) / name, dest / name)
        if "summary.md" in kept:
            text = (Path(tmp) / "summary.md").read_text()
            write_text_atomic(dest / "summary.md", portable_summary(text, command, kept))
    write_text_atomic(dest / "command.txt", command + "\n")
    return dest
