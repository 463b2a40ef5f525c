"""``drumpost validate``: the paper's qualitative findings; comparison with reference curves."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from ..errors import OptionError
from ..findings import Group
from ..outputs import check_all_writable
from ..report_groups import plateau_rows
from ..runfolder import discover_run
from ..series import Series, segregation_series, series_from_csv
from . import _common as c
from .segregation import FILES_HINT

NAME = "validate"
HELP = "the paper's qualitative findings; compare with references"
DESCRIPTION = (
    "Checks S0 ~ 0.5, fast fall, plateau, S_wet < S_dry (labels containing "
    "'dry'/'wet'); with --reference, RMS and plateau differences against a CSV with "
    "columns revolutions,S[,S_err]. Ensembles: --group LABEL RUN [RUN ...]. Every comparison "
    "is decided at 95 % (pass / FAIL / not resolved). Exit status 1 if a check fails."
)


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("runs", nargs="*", metavar="RUN", help="S CSVs or run folders (each alone)")
    p.add_argument("--labels", help="comma-separated labels (e.g. dry,wet)")
    p.add_argument(
        "--reference",
        action="append",
        metavar="[LABEL=]CSV",
        help="reference curve for the run or ensemble LABEL (repeatable)",
    )
    p.add_argument("--tol-s0", type=float, default=0.05, help="tolerance of S0 about 0.5")
    p.add_argument("--json", help="write the results as JSON")
    p.add_argument("--plot", help="PNG of the runs and the reference")
    p.add_argument("--no-fail", action="store_true", help="exit 0 even if a check fails")
    c.add_groups(p)
    c.add_common(p)


def _series(a, item: str, lab: Optional[str]) -> Series:
    if not Path(item).is_dir():
        return series_from_csv(item, lab)
    run = discover_run(item, label=lab, particles_hint=FILES_HINT)
    ctx = c.context(a, run)
    geo = ctx.geometry
    return segregation_series(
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


def _runs(a) -> Tuple[List[Series], List[Group]]:
    """All runs (positional ones, then the groups' members) and the findings groups."""
    labels = c.labels(a, len(a.runs)) or [None] * len(a.runs)
    single = [_series(a, item, lab) for item, lab in zip(a.runs, labels)]
    groups = [Group(g, [_series(a, item, None) for item in items]) for g, items in c.groups(a)]
    if not single and not groups:
        raise OptionError("no runs given: RUN ... and/or --group LABEL RUN [RUN ...]")
    runs = single + [m for g in groups for m in g.members]
    names = [r.label for r in runs]
    if len(set(names)) != len(names):
        raise OptionError(f"run labels must differ, got {names}; rename files or use --labels")
    return runs, [Group(r.label, [r]) for r in single] + groups


def _ensemble_means(found) -> List[Series]:
    """The ensembles' mean S(t) as series labelled by the group (for --reference)."""
    out = []
    for g in found:
        if g.ensemble and g.series is not None:
            e = g.series
            key = {"revolutions": "revolutions", "time (s)": "time"}.get(g.members[0].xlabel)
            rows = [{"step": int(st), "S": float(m)} for st, m in zip(e.steps, e.mean)]
            for row, xx in zip(rows, e.x if key else ()):
                row[key] = float(xx)
            out.append(Series(g.label, rows))
    return out


def _references(a, runs: List[Series], result: Dict) -> Dict:
    """--reference [LABEL=]CSV against a run or an ensemble's mean curve (LABEL = group)."""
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


def _plot(path: str, found, refs: Dict) -> None:
    from ..plots import segregation_figure
    from ..report_groups import group_curves

    curves, stages = group_curves(found)
    ref = None
    if refs:
        lab, rr = next(iter(refs.items()))
        ref = {"x": rr["revolutions"], "S": rr["S"], "label": f"reference ({lab})"}
    xlabel = found[0].members[0].xlabel
    segregation_figure(curves, Path(path), xlabel=xlabel, reference=ref, stages=stages)


def _print(checks, found) -> None:
    for ch in checks:
        d = ch.as_dict()
        print(f"{d['result']:5s} {d['check']:18s} {d['run']:10s} {d['value']}  [{d['criterion']}]")
    for row in plateau_rows(found):
        if "mean" not in row:
            print(f"plateau {row['label']}: none ({row['warning']})")
            continue
        print(
            f"plateau {row['label']}: {row['mean']:.4f} +/- {row['se']:.2g} (SE, {row['kind']}, "
            f"{row['members']} run(s)), 95% CI [{row['ci95_low']:.4f}, {row['ci95_high']:.4f}], "
            f"window {row['window_start']:.3g}-{row['window_end']:.3g} "
            f"({row['window_frames']} frames)"
        )


def run(a) -> int:
    from ..findings import paper_checks

    runs, groups = _runs(a)
    check_all_writable([a.json, a.plot], a.force)
    found, checks = paper_checks(groups, tol_s0=a.tol_s0)
    result = {
        "checks": [ch.as_dict() for ch in checks],
        "plateaus": plateau_rows(found),
        "references": [],
    }
    refs = _references(a, runs + _ensemble_means(found), result)
    _print(checks, found)
    for r in result["references"]:
        print(
            f"ref   {r['run']}: RMS {r['rms_difference']:.4f} over {r['n_compared']} points, "
            f"plateau diff {r['plateau_difference']:.4f}, steady from {r['steady_start_run']:.3g}"
            f" (reference {r['steady_start_reference']:.3g})"
        )
    if a.json:
        Path(a.json).write_text(json.dumps(result, indent=2, default=float))
    if a.plot:
        _plot(a.plot, found, refs)
    failed = any(ch.passed is False for ch in checks)
    return 1 if failed and not a.no_fail else 0
