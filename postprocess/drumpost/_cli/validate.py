"""``drumpost validate``: the paper's qualitative findings; comparison with reference curves."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Dict, List

from ..errors import OptionError
from ..outputs import check_all_writable
from ..runfolder import discover_run
from ..series import Series, segregation_series, series_from_csv
from . import _common as c
from .segregation import FILES_HINT

NAME = "validate"
HELP = "the paper's qualitative findings; compare with references"
DESCRIPTION = (
    "Checks S0 ~ 0.5, fast fall, plateau, S_wet < S_dry (labels containing "
    "'dry'/'wet'); with --reference, RMS and plateau differences against a CSV with "
    "columns revolutions,S[,S_err]. Exit status 1 if a check fails."
)


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("runs", nargs="+", metavar="RUN", help="S CSVs or run folders")
    p.add_argument("--labels", help="comma-separated labels (e.g. dry,wet)")
    p.add_argument(
        "--reference",
        action="append",
        metavar="[LABEL=]CSV",
        help="reference curve for the run LABEL (repeatable)",
    )
    p.add_argument("--tol-s0", type=float, default=0.05, help="tolerance of S0 about 0.5")
    p.add_argument("--json", help="write the results as JSON")
    p.add_argument("--plot", help="PNG of the runs and the reference")
    p.add_argument("--no-fail", action="store_true", help="exit 0 even if a check fails")
    c.add_common(p)


def _runs(a) -> List[Series]:
    labels = a.labels.split(",") if a.labels else None
    runs: List[Series] = []
    for k, item in enumerate(a.runs):
        lab = labels[k] if labels and k < len(labels) else None
        if Path(item).is_dir():
            run = discover_run(item, label=lab, particles_hint=FILES_HINT)
            ctx = c.context(a, run)
            geo = ctx.geometry
            runs.append(
                segregation_series(
                    run.particles,
                    run.label,
                    c.species(a),
                    geo,
                    c.cell(a, geo, run.particles),
                    c.origin(a),
                    ctx.time_axis,
                    progress=not a.no_progress,
                    schedule=ctx.schedule,
                )
            )
        else:
            runs.append(series_from_csv(item, lab))
    return runs


def _references(a, runs: List[Series], result: Dict) -> Dict:
    from ..validate import compare_to_reference, read_reference

    refs = {}
    for spec in a.reference or []:
        lab, sep, path = spec.partition("=")
        if not sep:
            lab, path = runs[0].label, spec
        match = [r for r in runs if r.label == lab]
        if not match:
            raise OptionError(
                f"--reference {spec}: no run labelled {lab!r} (runs: {[r.label for r in runs]})"
            )
        ref = read_reference(path)
        refs[lab] = ref
        result["references"].append(
            {"run": lab, "reference": path, **compare_to_reference(match[0], ref)}
        )
    return refs


def _plot(path: str, runs: List[Series], refs: Dict) -> None:
    from ..plots import segregation_figure

    curves = [{"label": r.label, "x": r.x()[0], "S": r.array("S")} for r in runs]
    ref = None
    if refs:
        lab, rr = next(iter(refs.items()))
        ref = {"x": rr["revolutions"], "S": rr["S"], "label": f"reference ({lab})"}
    segregation_figure(curves, Path(path), xlabel=runs[0].x()[1], reference=ref)


def run(a) -> int:
    from ..validate import qualitative_checks

    runs = _runs(a)
    check_all_writable([a.json, a.plot], a.force)
    checks = qualitative_checks(runs, tol_s0=a.tol_s0)
    result = {"checks": [ch.as_dict() for ch in checks], "references": []}
    refs = _references(a, runs, result)
    for ch in checks:
        d = ch.as_dict()
        print(f"{d['result']:5s} {d['check']:18s} {d['run']:10s} {d['value']}  [{d['criterion']}]")
    for r in result["references"]:
        print(
            f"ref   {r['run']}: RMS {r['rms_difference']:.4f} over {r['n_compared']} points, "
            f"plateau diff {r['plateau_difference']:.4f}, steady from {r['steady_start_run']:.3g}"
            f" (reference {r['steady_start_reference']:.3g})"
        )
    if a.json:
        Path(a.json).write_text(json.dumps(result, indent=2, default=float))
    if a.plot:
        _plot(a.plot, runs, refs)
    failed = any(ch.passed is False for ch in checks)
    return 1 if failed and not a.no_fail else 0
