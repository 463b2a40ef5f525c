"""``drumpost segregation``: S per frame of one or several runs."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import List

from ..outputs import check_all_writable, write_csv
from ..series import CSV_COLUMNS, Series, segregation_series, series_from_csv
from ..stages import detect_stages
from . import _common as c

NAME = "segregation"
HELP = "segregation index S per frame (Gao et al. 2011, Eq. 5-7)"
DESCRIPTION = (
    "Segregation index S of every frame. DUMP arguments that are files form one run; "
    "each directory argument is a run folder (its particle dumps), so several runs "
    "can be overlaid."
)


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("dumps", nargs="+", metavar="DUMP", help="particle dump files or run folders")
    p.add_argument(
        "--csv", help="write step,time,revolutions,S (with a leading 'run' column for several runs)"
    )
    p.add_argument("--plot", help="write the S curve(s) as PNG")
    p.add_argument("--labels", help="comma-separated run labels (e.g. dry,wet)")
    p.add_argument(
        "--overlay",
        action="append",
        metavar="LABEL=CSV",
        help="add a curve from a CSV written earlier (repeatable)",
    )
    p.add_argument("--show-stages", action="store_true", help="mark the mixing stages in --plot")
    p.add_argument("--quiet", action="store_true", help="print nothing")
    c.add_common(p)


#: what segregation and validate offer when a run folder holds no particle dumps
FILES_HINT = "give the particle dump files as arguments instead"


def _series(a) -> tuple:
    runs = c.expand(a.dumps, FILES_HINT)
    labels = c.labels(a, len(runs))
    series: List[Series] = []
    for k, run in enumerate(runs):
        ctx = c.context(a, run)
        series.append(
            segregation_series(
                run.particles,
                labels[k] if labels else run.label,
                c.species(a),
                ctx.geometry,
                c.cell(a, ctx.geometry, run.particles),
                c.origin(a),
                ctx.time_axis,
                progress=not a.no_progress,
                schedule=ctx.schedule,
            )
        )
    for spec in a.overlay or []:
        lab, _, path = spec.rpartition("=")
        series.append(series_from_csv(path, lab or None))
    return series, len(runs)


def _print_table(series: List[Series]) -> None:
    many = len(series) > 1
    print(("run," if many else "") + ",".join(CSV_COLUMNS))
    for s in series:
        for r in s.rows:
            vals = [("" if r.get(k) in (None, "") else str(r.get(k))) for k in CSV_COLUMNS]
            print((s.label + "," if many else "") + ",".join(vals))


def run(a) -> int:
    check_all_writable([a.csv, a.plot], a.force)
    series, n_runs = _series(a)
    if a.csv:
        if n_runs == 1:
            write_csv(a.csv, series[0].rows, CSV_COLUMNS, a.force)
        else:
            rows = [{"run": s.label, **r} for s in series[:n_runs] for r in s.rows]
            write_csv(a.csv, rows, ("run", *CSV_COLUMNS), a.force)
    stages = []
    for s in series:
        x, xl = s.x()
        st = detect_stages(x, s.array("S"))
        stages.append(st)
        if not a.quiet:
            print(
                f"# {s.label}: {len(s.rows)} frames, S first {s.array('S')[0]:.4f}, "
                f"last {s.array('S')[-1]:.4f}"
            )
            if st:
                print(
                    f"#   stages ({xl}): fast mixing ends {st.x_fast_end:.4g}, steady from "
                    f"{st.x_steady_start:.4g} at S_ss = {st.S_steady:.4f} "
                    f"(reached: {'yes' if st.steady_reached else 'no'})"
                )
    if not a.csv and not a.quiet:
        _print_table(series)
    if a.plot:
        from ..plots import segregation_figure

        curves = []
        for s in series:
            x, xl = s.x()
            curves.append({"label": s.label, "x": x, "S": s.array("S")})
        segregation_figure(
            curves, Path(a.plot), xlabel=xl, stages=stages if a.show_stages else None
        )
    return 0
