"""``drumpost snapshot``: species-coloured cross-sections (and composition maps) of frames."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import List

import numpy as np

from ..errors import DrumpostError, OptionError
from ..outputs import check_all_writable
from ..series import segregation_series
from . import _common as c

NAME = "snapshot"
HELP = "species-coloured cross-section pictures"
DESCRIPTION = "Pictures of chosen frames (default: the last)."


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("dumps", nargs="+", metavar="DUMP")
    p.add_argument("-o", "--output", default="snapshots", help="output folder")
    p.add_argument("--time", help="comma-separated times, s (nearest frames)")
    p.add_argument("--step", help="comma-separated steps")
    p.add_argument(
        "--composition",
        action="store_true",
        help="also the map of the per-cell volume fraction a_i",
    )
    p.add_argument("--title", default="", help="title prefix")
    c.add_common(p)


def _steps(a, ctx: c.Context, sp) -> List[int]:
    if a.step:
        return [int(s) for s in a.step.split(",")]
    paths, geo = ctx.run.particles, ctx.geometry
    s = segregation_series(
        paths,
        "run",
        sp,
        geo,
        c.cell(a, geo, paths),
        c.origin(a),
        ctx.time_axis,
        progress=not a.no_progress,
        schedule=ctx.schedule,
    )
    if not a.time:
        return [int(s.rows[-1]["step"])]
    t = s.array("time")
    if not np.all(np.isfinite(t)):
        raise OptionError("--time needs frame times: give --dt or a log")
    st = [int(r["step"]) for r in s.rows]
    return sorted({st[int(np.argmin(np.abs(t - float(x))))] for x in a.time.split(",")})


def run(a) -> int:
    from ..frames import load_particle_frames
    from ..plots import composition_figure, particle_figure
    from ..segregation import segregation_of_frame

    ctx = c.context(a, c.files_run(a.dumps))
    paths, ta, geo, sp = ctx.run.particles, ctx.time_axis, ctx.geometry, c.species(a)
    steps = _steps(a, ctx, sp)
    out = Path(a.output)
    frames = load_particle_frames(paths, steps)
    planned = []
    for st in steps:
        if st not in frames:
            raise DrumpostError(f"no frame with step {st} in the given dumps")
        planned.append((st, out / f"snapshot_{st}.png"))
        if a.composition:
            planned.append((st, out / f"composition_{st}.png"))
    check_all_writable([p for _, p in planned], a.force)
    out.mkdir(parents=True, exist_ok=True)
    for st, p in planned:
        fr = frames[st]
        t = ta.time(st, fr.time)
        rev = ta.revolutions(st, t)
        cs = segregation_of_frame(fr, sp, geo, c.cell(a, geo, paths), c.origin(a))
        when = f"t = {t:.1f} s" if t is not None else f"step {st}"
        if rev is not None:
            when += f" ({rev:.2f} rev)"
        title = f"{a.title} {when}, S = {cs.index():.3f}".strip()
        if p.name.startswith("snapshot"):
            particle_figure(fr, sp, geo, title, p)
        else:
            composition_figure(cs, geo, title, p, tracked=sp.tracked_label())
        print(p)
    return 0
