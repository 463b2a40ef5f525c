"""``drumpost stages``: the mixing stages of S curves, as JSON."""

from __future__ import annotations

import argparse
import json

from ..series import series_from_csv
from ..stages import detect_stages

NAME = "stages"
HELP = "mixing stages of S curves (fast, competition, steady)"
DESCRIPTION = "Apply the documented stage rule to S CSVs; prints JSON."


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("csv", nargs="+", help="CSV files written by 'drumpost segregation'")
    p.add_argument("--window", type=int, default=5, help="smoothing window, points")
    p.add_argument("--tail", type=float, default=0.2, help="final fraction used for the plateau")
    p.add_argument("--band-min", type=float, default=0.01, help="minimum plateau half-band in S")
    p.add_argument(
        "--slope-fraction",
        type=float,
        default=0.25,
        help="fast mixing ends when -dS/dx falls below this fraction of its peak",
    )


def run(a) -> int:
    out = []
    for path in a.csv:
        s = series_from_csv(path)
        x, xl = s.x()
        st = detect_stages(
            x,
            s.array("S"),
            window=a.window,
            tail=a.tail,
            band_min=a.band_min,
            slope_fraction=a.slope_fraction,
        )
        row = {"file": str(path), "x": xl}
        row.update(st.as_dict() if st else {"error": "fewer than 5 frames"})
        out.append(row)
    print(json.dumps(out if len(out) > 1 else out[0], indent=2))
    return 0
