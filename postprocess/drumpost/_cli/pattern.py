"""``drumpost pattern``: petal (with count) / moon / mixed for one frame."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..outputs import check_all_writable
from . import _common as c

NAME = "pattern"
HELP = "classify the pattern: petal (with count) / moon / mixed"
DESCRIPTION = (
    "Angular Fourier spectrum of the large-particle fraction on rings about the bed "
    "centroid (rule in docs)."
)


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("dumps", nargs="+", metavar="DUMP")
    p.add_argument("--step", type=int, help="frame (default last)")
    p.add_argument(
        "--n-theta",
        type=int,
        default=None,
        help="angular bins (default 36, fewer for a sparse bed)",
    )
    p.add_argument("--m-max", type=int, default=12, help="largest mode considered")
    p.add_argument(
        "--min-amplitude",
        type=float,
        default=0.08,
        help="smallest petal amplitude of the large fraction",
    )
    p.add_argument(
        "--min-core-contrast",
        type=float,
        default=0.15,
        help="outer minus inner large fraction needed for 'moon'",
    )
    p.add_argument("--plot", help="PNG of the spectrum")
    c.add_common(p)


def run(a) -> int:
    from ..frames import pick_frame
    from ..pattern import classify_pattern

    ctx = c.context(a, c.files_run(a.dumps))
    fr = pick_frame(ctx.run.particles, a.step)
    res = classify_pattern(
        fr,
        c.species(a),
        ctx.geometry,
        n_theta=a.n_theta,
        m_max=a.m_max,
        min_amplitude=a.min_amplitude,
        min_core_contrast=a.min_core_contrast,
    )
    d = {"step": fr.step, **res.as_dict(), "spectrum": res.spectrum}
    print(json.dumps(d, indent=2))
    if a.plot:
        from ..plots import pattern_spectrum_figure

        check_all_writable([a.plot], a.force)
        pattern_spectrum_figure([{"label": f"step {fr.step}", **d}], Path(a.plot))
    return 0
