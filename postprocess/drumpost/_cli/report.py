"""``drumpost report``: run folder(s) -> figures, CSVs, summary.md/.html."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import OptionError
from ..geometry import DrumGeometry
from ..runfolder import discover_run
from . import _common as c

NAME = "report"
HELP = "run folder(s) -> figures, CSVs, summary.md/.html"
DESCRIPTION = (
    "Full report of one run, a dry + wet pair, or ensembles (--group LABEL RUN [RUN ...]): "
    "S(t), plateau means with their uncertainty, the paper's checks decided at 95 %, "
    "pictures and force networks per run."
)


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("runs", nargs="*", metavar="RUN", help="run folders (each reported alone)")
    p.add_argument(
        "-o", "--output", required=True, help="report folder (must be new or empty unless --force)"
    )
    p.add_argument("--labels", help="comma-separated run labels (default: folder names)")
    p.add_argument("--particles", help="glob of particle dumps in a run folder")
    p.add_argument("--pairs", help="glob of pair dumps in a run folder")
    p.add_argument("--bridges", help="glob of separate bridge dumps in a run folder")
    p.add_argument(
        "--times",
        help="snapshot times, s (default: the paper's 120,260,340,360 "
        "within the run, else 4 evenly spaced frames)",
    )
    p.add_argument("--animation", action="store_true", help="also write an animation per run")
    p.add_argument(
        "--dpi",
        type=int,
        default=150,
        help="resolution of the figures (default 150; 200-300 for paper-scale beds)",
    )
    p.add_argument("--fps", type=float, default=5.0, help="animation frames per second")
    c.add_groups(p)
    c.add_pairs(p)
    c.add_common(p)


def run(a) -> int:
    from ..report import ReportOptions, make_report

    labels = c.labels(a, len(a.runs)) or [None] * len(a.runs)
    groups = c.groups(a)
    items = list(zip(a.runs, labels)) + [(r, None) for _, rs in groups for r in rs]
    if not items:
        raise OptionError("no runs given: RUN ... and/or --group LABEL RUN [RUN ...]")
    runs = [
        discover_run(
            r, label=lab, particles=a.particles, pairs=a.pairs, bridges=a.bridges, log=a.log
        )
        for r, lab in items
    ]
    k = len(a.runs)
    for _, rs in groups:  # members are named by their run folders
        rs[:] = [run.label for run in runs[k : k + len(rs)]]
        k += len(rs)
    times = [float(t) for t in a.times.split(",")] if a.times else None
    opts = ReportOptions(
        species=c.species(a),
        geometry=DrumGeometry(
            axis=a.axis, centre=tuple(c.floats(a.centre, 2, "--centre")), radius=a.radius or 1.0
        ),
        cell=c.cell_option(a)[0],
        cell_default=c.cell_option(a)[1],
        command=getattr(a, "command_line", None),
        radius_from_log=a.radius is None,
        origin=c.origin(a),
        dt=a.dt,
        rpm=a.rpm,
        start_step=a.start_step,
        times=times,
        layout=c.layout(a),
        bridge_column=a.bridge_column,
        animation=a.animation,
        fps=a.fps,
        progress=not a.no_progress,
        dpi=a.dpi,
    )
    md = make_report(runs, Path(a.output), opts, force=a.force, groups=groups)
    print(f"report written: {md} (and summary.html, figures, CSVs in {md.parent})")
    return 0
