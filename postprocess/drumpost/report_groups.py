"""The report's groups (one run or an ensemble per label): S(t) curves with their spread and
plateau for the segregation figure, and the plateau and member tables (CSV rows, markdown).

The numbers come from :mod:`drumpost.findings` (plateaus, verdicts) and
:mod:`drumpost.ensemble` (S(t) across members); nothing is computed twice here.
"""

from __future__ import annotations

import math
from typing import Dict, List, Optional, Sequence, Tuple

from .findings import GroupFindings
from .plateau import Plateau
from .significance import CONFIDENCE
from .stages import Stages

__all__ = [
    "FIGURE_CAPTION",
    "group_curves",
    "plateau_rows",
    "member_rows",
    "md_plateaus",
    "md_members",
    "PLATEAU_COLUMNS",
    "MEMBER_COLUMNS",
]

FIGURE_CAPTION = (
    "Segregation index S (Gao et al. 2011, Eq. 5-7); dashed: end of fast mixing, dotted: start "
    "of steady state; horizontal line: plateau mean over its window; shaded: for one run the "
    "frame fluctuation (+/- 1 s.d. of the frames in the window), for an ensemble the member "
    "spread (+/- 1 s.d. across members at each frame, members as thin lines); diamond with bar: "
    "the plateau mean's 95 % confidence interval (the uncertainty of the mean); dash-dot: S of a "
    "random mix of the final frame, the floor of perfect mixing with these cells"
)

PLATEAU_COLUMNS = [
    "label", "kind", "members", "window_start", "window_end", "window_frames",
    "steady_reached", "mean", "se", "dof", "ci95_low", "ci95_high", "tau_frames",
    "frame_fluctuation", "member_spread", "member_se_rms", "warning",
]  # fmt: skip

MEMBER_COLUMNS = [
    "group", "member", "plateau_mean", "plateau_se", "window", "steady_reached",
    "fast_share", "fast_share_se", "fast_fall", "competition", "pattern",
]  # fmt: skip


def _plateau_dict(p: Plateau, fluctuation: Optional[float]) -> Dict:
    lo, hi = p.estimate.interval(CONFIDENCE)
    return {
        "mean": p.estimate.mean,
        "low": lo,
        "high": hi,
        "start": p.window.start,
        "end": p.window.end,
        "fluctuation": fluctuation,
    }


def group_curves(found: Sequence[GroupFindings]) -> Tuple[List[Dict], List[Optional[Stages]]]:
    """Curves for :func:`drumpost.plots.segregation_figure` and the stages to mark."""
    curves, stages = [], []
    for g in found:
        if g.ensemble and g.series is not None:
            cur = {
                "label": f"{g.label} (mean of {len(g.members)})",
                "x": g.series.x,
                "S": g.series.mean,
                "spread": g.series.spread,
                "members": list(g.series.values),
            }
            st = g.plateau.stages if g.plateau is not None else None
            fluct = None
        else:
            m = g.members[0]
            cur = {"label": g.label, "x": m.x, "S": m.S}
            st = m.stages
            fluct = g.plateau.estimate.spread if g.plateau is not None else None
        if g.plateau is not None:
            cur["plateau"] = _plateau_dict(g.plateau, fluct)
        curves.append(cur)
        stages.append(st)
    return curves, stages


def plateau_rows(found: Sequence[GroupFindings]) -> List[Dict]:
    rows = []
    for g in found:
        row: Dict[str, object] = {"label": g.label, "members": len(g.members)}
        if g.plateau is None:
            row["warning"] = g.notes.get("plateau") or next(
                iter(g.members[0].notes.values()), "no plateau"
            )
            rows.append(row)
            continue
        e, w = g.plateau.estimate, g.plateau.window
        lo, hi = e.interval(CONFIDENCE)
        row.update(kind=e.kind, window_start=w.start, window_end=w.end, window_frames=w.frames)
        row.update(steady_reached=w.steady_reached, mean=e.mean, se=e.se, dof=e.dof)
        row.update(ci95_low=lo, ci95_high=hi, warning=e.warning or "")
        if e.kind == "ensemble":
            own = [m.se for m in g.plateau.members.values()]
            row["member_spread"] = e.spread
            row["member_se_rms"] = math.sqrt(sum(v * v for v in own) / len(own))
        else:
            row.update(tau_frames=e.tau, frame_fluctuation=e.spread)
        rows.append(row)
    return rows


def member_rows(found: Sequence[GroupFindings], patterns: Dict[str, str]) -> List[Dict]:
    """One row per member of every group: its own plateau, fast-fall share and verdicts."""
    rows = []
    for g in found:
        for m in g.members:
            row: Dict[str, object] = {"group": g.label, "member": m.label}
            if m.plateau is not None:
                e = m.plateau.estimate
                row.update(plateau_mean=e.mean, plateau_se=e.se, window=m.plateau.window.text())
            row["steady_reached"] = bool(m.stages and m.stages.steady_reached)
            if m.fast_share is not None:
                row.update(fast_share=m.fast_share.mean, fast_share_se=m.fast_share.se)
            row["fast_fall"] = m.fast.describe("share", "0.5") if m.fast else "-"
            row["competition"] = (
                m.competition.describe("S_comp", "P") if m.competition else "no stage"
            )
            row["pattern"] = patterns.get(m.label, "-")
            rows.append(row)
    return rows


def md_plateaus(found: Sequence[GroupFindings], unit: str = "") -> List[str]:
    md = [
        "",
        "## Plateau means and their uncertainty",
        "",
        "Plateau P = mean of S over the steady stage (window below). One run: standard error of "
        "a time average (Sokal's integrated autocorrelation time τ); ensemble: spread of the "
        "member means / sqrt(members). Frame fluctuation and member spread are the scatter, not "
        "the uncertainty of P.",
        "",
        "| group | members | window | P ± SE | 95 % CI | τ (frames) | fluctuation / spread |"
        " note |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r, g in zip(plateau_rows(found), found):
        if g.plateau is None:
            md.append(f"| {g.label} | {len(g.members)} | - | - | - | - | - | {r['warning']} |")
            continue
        e = g.plateau.estimate
        tau = f"{e.tau:.1f}" if e.kind == "time average" else "-"
        scatter = f"{e.spread:.4f}"
        if "member_se_rms" in r:
            scatter += f" (members' own SE {r['member_se_rms']:.4f})"
        md.append(
            f"| {g.label} | {len(g.members)} | {g.plateau.window.text(unit)} | {e.text()} | "
            f"[{r['ci95_low']:.4f}, {r['ci95_high']:.4f}] | {tau} | {scatter} | "
            f"{e.warning or ''} |"
        )
    return md


def md_members(found: Sequence[GroupFindings], patterns: Dict[str, str]) -> List[str]:
    if not any(g.ensemble for g in found):
        return []
    md = ["", "## Ensemble members", ""]
    for g in found:
        if g.ensemble:
            names = [m.label for m in g.members]
            kinds = [patterns.get(n, "none") for n in names]
            count = ", ".join(f"{k} {kinds.count(k)}" for k in sorted(set(kinds)))
            md.append(f"- {g.label}: {', '.join(names)}; final pattern: {count}")
    md += [
        "",
        "| group | member | P ± SE (own steady stage) | steady | fast-fall share | "
        "fast fall | competition stage | pattern |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in member_rows([g for g in found if g.ensemble], patterns):
        p = f"{r['plateau_mean']:.4f} ± {r['plateau_se']:.2g}" if "plateau_mean" in r else "-"
        q = f"{r['fast_share']:.0%} ± {r['fast_share_se']:.0%}" if "fast_share" in r else "-"
        md.append(
            f"| {r['group']} | {r['member']} | {p} | {'yes' if r['steady_reached'] else 'no'} | "
            f"{q} | {r['fast_fall']} | {r['competition']} | {r['pattern']} |"
        )
    return md
