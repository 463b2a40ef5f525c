"""``drumpost animate``: one picture per frame, written as GIF or MP4."""

from __future__ import annotations

import argparse

from ..outputs import check_all_writable
from . import _common as c

NAME = "animate"
HELP = "animation of a run (GIF via pillow, MP4 with ffmpeg)"
DESCRIPTION = "One picture per frame, written as GIF or MP4."


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("dumps", nargs="+", metavar="DUMP")
    p.add_argument("-o", "--output", required=True, help="output .gif or .mp4")
    p.add_argument("--fps", type=float, default=5.0, help="frames per second")
    p.add_argument("--every", type=int, default=1, help="use every N-th frame")
    p.add_argument("--dpi", type=int, default=80, help="resolution")
    p.add_argument("--title", default="", help="title prefix")
    c.add_common(p)


def run(a) -> int:
    from ..animate import make_animation

    check_all_writable([a.output], a.force)
    ctx = c.context(a, c.files_run(a.dumps))
    paths, geo = ctx.run.particles, ctx.geometry
    n = make_animation(
        paths,
        a.output,
        c.species(a),
        geo,
        ctx.time_axis,
        fps=a.fps,
        every=a.every,
        dpi=a.dpi,
        title=a.title,
        cell=c.cell(a, geo, paths),
        progress=not a.no_progress,
    )
    print(f"{a.output}: {n} frames")
    return 0
