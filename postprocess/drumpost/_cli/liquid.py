"""``drumpost liquid``: where the liquid sits (liquid migration), per species and radial ring."""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import List, Optional

from ..errors import OptionError
from ..outputs import check_all_writable, write_csv
from . import _common as c

NAME = "liquid"
HELP = "liquid per species and radial ring (runs with liquid migration)"
DESCRIPTION = (
    "Film and held liquid (film + half of each bridge) over the particle volume, per species and "
    "per radial ring of the drum, from the dump columns f_liquidFilm f_liquidInBridges (-var "
    "liquid_migration 1 -var dump_liquid 1); several runs: an ensemble (mean over the members, "
    "95 % interval). Rule in docs/postprocessing.md."
)
HINT = "a run of the wet case with -var liquid_migration 1 -var dump_liquid 1"


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("runs", nargs="+", metavar="RUN", help="run folders (or the dumps of one run)")
    p.add_argument("--step", type=int, help="frame of every run (default: each run's last)")
    p.add_argument("--rings", type=int, default=5, help="radial rings of equal width (default 5)")
    p.add_argument(
        "--content",
        type=float,
        default=None,
        help="starting liquid content c_0 (default: run.params liquid_content)",
    )
    p.add_argument("--csv", help="CSV of the cells")
    p.add_argument(
        "--series",
        metavar="CSV",
        help="CSV of the whole bed's cells per species at every frame all runs share (the "
        "liquid's drift over time); the picture then shows it too",
    )
    p.add_argument("--plot", help="PNG: the first run's frame and the ring profiles")
    c.add_common(p)


def _content(a, runs) -> float:
    """c_0 from --content or the runs' run.params (the same in every run)."""
    if a.content is not None:
        if not 0 < a.content <= 0.2:
            raise OptionError(f"--content must be in (0, 0.2], got {a.content}")
        return a.content
    found = {r.params.get("liquid_content") for r in runs}
    if None in found:
        raise OptionError("a run has no liquid_content in its run.params: pass --content C0")
    if len(found) > 1:
        raise OptionError(f"the runs start with different liquid contents {sorted(found)}")
    return float(found.pop())


def _print(rows: List[dict], content: float) -> None:
    print(f"{'species':8} {'ring':>4} {'r/R':>9} {'particles':>9}  held/c0 (95 %)        film/c0")
    for r in rows:
        lo, hi = r["held_content_low"] / content, r["held_content_high"] / content
        ci = f"[{lo:.3f}, {hi:.3f}]" if math.isfinite(hi) else "(one run)"
        print(
            f"{r['species']:8} {r['ring']:>4} {r['r_in/R']:4.2f}-{r['r_out/R']:4.2f} "
            f"{r['particles']:9.1f}  {r['held_content'] / content:6.3f} {ci:16} "
            f"{r['film_content'] / content:6.3f}"
        )


def _every_frame(run, species, ctx, rings: int, revs: dict, progress: bool) -> dict:
    """cell_rows of every particle frame of the run by step; revs[step] = its revolutions."""
    from ..liquid import BRIDGES, FILM, cell_rows, liquid_frame
    from ..particles import GEOMETRY_COLUMNS
    from ..progress import frames_with_progress

    out = {}
    cols = (*GEOMETRY_COLUMNS, FILM, BRIDGES)
    for _, fr in frames_with_progress(run.particles, f"liquid {run.label}", progress, cols):
        out[fr.step] = cell_rows(liquid_frame(fr, species, ctx.geometry, rings))
        t = ctx.time_axis.time(fr.step, fr.time)
        revs.setdefault(fr.step, ctx.time_axis.revolutions(fr.step, t))
    return out


def run(a) -> int:
    from ..frames import pick_frame
    from ..liquid import VALUES, cell_rows, ensemble_rows, liquid_frame, series_rows

    check_all_writable([a.csv, a.plot, a.series], a.force)
    runs = c.expand(a.runs, HINT)
    content = _content(a, runs)
    sp = c.species(a)
    members: List[List[dict]] = []
    over_time: List[dict] = []
    revs: dict = {}
    first: Optional[tuple] = None
    for r in runs:
        ctx = c.context(a, r)
        fr = pick_frame(r.particles, a.step)
        lf = liquid_frame(fr, sp, ctx.geometry, a.rings)
        members.append(cell_rows(lf))
        first = first or (fr, lf, ctx.geometry)
        if a.series:
            over_time.append(_every_frame(r, sp, ctx, a.rings, revs, not a.no_progress))
    rows = ensemble_rows(members)
    series = series_rows(over_time, revs) if a.series else None
    _print(rows, content)
    cols = ["species", "ring", "r_in/R", "r_out/R", "members", "particles"]
    cols += [f"{v}{s}" for v in VALUES for s in ("", "_low", "_high")]
    if a.csv:
        write_csv(a.csv, [{**r, "c_0": content} for r in rows], [*cols, "c_0"], force=True)
    if a.series:
        out = [{**r, "c_0": content} for r in series]
        write_csv(a.series, out, ["step", "revolutions", *cols, "c_0"], force=True)
    if a.plot:
        from ..plots import liquid_figure

        fr, lf, geo = first
        title = f"{len(runs)} run{'s' if len(runs) > 1 else ''}, c_0 = {content:g}"
        liquid_figure(fr, lf.held_content, rows, content, sp, geo, title, Path(a.plot), series)
    return 0
