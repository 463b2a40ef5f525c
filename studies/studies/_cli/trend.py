"""``studies trend``: the paper's measures against drum size, and whether they extrapolate."""

from __future__ import annotations

import argparse
from pathlib import Path

from .. import trend
from ..paths import FIGURES
from ..runner import StudyError
from . import _common as c

NAME = "trend"
HELP = "the findings against drum size"
DESCRIPTION = trend.__doc__


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "inputs",
        nargs="+",
        metavar="STUDY[:SETTING]",
        help="studies with findings (`studies findings`); SETTING a setting name such as "
        "f0.1_k1 (default: the study's first setting)",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        help="folder of trend.csv / trend.json (default RESULTS/trend)",
    )
    p.add_argument(
        "--figure", default=str(FIGURES / "scale_trend.png"), help="the figure, or 'none'"
    )


def run(a: argparse.Namespace) -> int:
    out = a.out if a.out is not None else a.results / "trend"
    fig = c.figure(a.figure)
    try:
        doc = trend.run(a.inputs, a.config, a.results, out, fig)
    except trend.TrendError as e:
        raise StudyError(str(e)) from None
    fits = doc["scale fits"]
    for v in fits["fits"]:
        if v["model"] == fits["model"]:
            print(f"{v['label']}: {v['sentence']}")
    for b in fits["backtests"]:
        if b["model"] == fits["model"]:
            print(f"backtest {b['label']} at {b['target [mm]']:g} mm: {b['verdict']}")
    print(
        f"trend of {len(doc['rows'])} rows: {out / 'trend.csv'}, {out / 'trend_fit.csv'}, "
        f"{out / 'trend_backtest.csv'}, {out / 'trend.json'}"
    )
    if fig is not None:
        print(f"figure: {fig}")
    return 0
