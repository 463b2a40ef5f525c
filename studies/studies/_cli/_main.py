"""``studies COMMAND``: one module per command (``add_args`` + ``run``), registered here."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

from ..config import DEFAULT_CONFIG, ConfigError
from ..paths import REPO, RESULTS, RUNS
from ..runner import StudyError
from . import compare, findings, freeze, liquid, report, run, status, trend

DESCRIPTION = """Ensembles of drum runs: members = case (dry|wet) x setting (dt/t_crit, k_n factor)
x insertion seed.

Studies are defined in studies/ensemble_studies.toml. Each member is one run of
cases/drum_{dry,wet}.in from a FROZEN copy of the case files and the binary (so that changes on
main do not alter a running study), one at a time; a finished member (its result files present
and complete) is never rerun, an interrupted one resumes from its newest checkpoint (or starts
again cleanly when it has none). Per member a small result goes to
studies/results/<study>/<member>/ (S.csv, thermo.csv, member.json), the run folder to
runs/ensemble/<study>/<member>/ (dumps; not committed), progress lines to
runs/ensemble/<study>/ensemble.log. After every member the per-setting aggregates (mean S(t) ±
SE, errors against the reference setting) are rewritten, with a table and a figure."""

EPILOG = """examples:
    studies freeze 1a2b3c4                   # frozen case tree + binary for that commit
    nohup .venv/bin/studies run dtkn60 --case dry \\
        > runs/ensemble/dtkn60.nohup 2>&1 &  # start or resume (same command)
    studies status dtkn60                    # members finished, CPU times
    studies report dtkn60 --markdown         # aggregates, figure, table
    studies findings dtkn60                  # the paper's findings, dry vs wet ensembles
    studies trend findings40 dtkn60          # the findings against drum size
    studies compare findings60 fill60        # two ensembles of one drum, B - A
    studies liquid mig60_on                  # where the liquid sits (liquid migration)
"""

#: the commands, in the order ``studies --help`` lists them
COMMANDS = (run, status, report, findings, liquid, trend, compare, freeze)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="studies",
        description=DESCRIPTION,
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--config", type=Path, default=DEFAULT_CONFIG, help="study definitions (TOML)")
    ap.add_argument("--runs", type=Path, default=RUNS, help="parent of the run folders")
    ap.add_argument("--results", type=Path, default=RESULTS, help="parent of the result folders")
    ap.add_argument(
        "--frozen-root",
        type=Path,
        default=REPO.parent / "frozen",
        help="frozen case trees (study-<sha>/) and binaries (bin/liggghts-<sha>)",
    )
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for cmd in COMMANDS:
        p = sub.add_parser(
            cmd.NAME,
            help=cmd.HELP,
            description=cmd.DESCRIPTION,
            formatter_class=argparse.RawDescriptionHelpFormatter,
        )
        cmd.add_args(p)
        p.set_defaults(func=cmd.run)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    a = build_parser().parse_args(argv)
    try:
        return int(a.func(a) or 0)
    except (StudyError, ConfigError) as e:
        print(f"studies {a.command}: error: {e}", file=sys.stderr)
        return 2
