"""The paper's qualitative findings (Gao et al. 2011, section 4, Fig. 6) as checks, for single
runs and for ensembles, every comparison decided by :mod:`drumpost.significance`.

A *group* is one setting (label such as ``dry`` or ``wet``): one run, or an ensemble of members
(insertion seeds). Per member, with its own stages (:mod:`drumpost.stages`) and plateau window
(:mod:`drumpost.plateau`):

- ``S0``: |S0 - 0.5| <= ``tol_s0`` (fully separated start, 1:1 volumes); no uncertainty (the
  first frame is the constructed initial state).
- ``fast fall``: share q = (S0 - S(x1)) / (S0 - P) of the total drop removed by the fast stage,
  with P the plateau mean; passes when q > 0.5 is resolved and the stage ends in the first half of
  the record (for an ensemble: the stage of the ensemble-mean curve). SE of q by propagation:
  sqrt(σ² + q² SE_P²) / (S0 - P), σ the frame fluctuation in the plateau window (the noise of the
  single frame at x1), degrees of freedom those of SE_P.
- ``plateau``: the steady state is reached (stage rule 6); value: P ± SE over the window.
- ``competition stage``: the mean of S over [x1, x2) against the plateau mean. The stage has a
  trend, so the SE of its mean is the time-average SE of the residuals about a straight-line fit
  over the stage. The paper: dry falls further (resolved >), wet rises slightly (resolved <). For
  labels with neither word it is informative. Needs 5 frames in [x1, x2).
- ``wet < dry`` (a group labelled dry and one labelled wet): the plateau means compared. For
  one run each, the SE is that of the two time averages: it compares these two realisations and
  does not contain the variability between insertion seeds, which an ensemble's spread does.

Ensembles (>= 2 members; a member with another output schedule is refused with
:class:`drumpost.ensemble.ScheduleMismatchError`): the plateau is
:func:`drumpost.plateau.ensemble_plateau` (window: the steady stage of the ensemble-mean curve);
q and the competition difference are averaged over the members with the SE of their spread; each
check also states the fraction of members that show the finding by the single-run rule
(``wet < dry``: the fraction of (wet, dry) member pairs).

Results: ``pass`` (resolved in the paper's direction), ``FAIL`` (resolved against it, or a
criterion without uncertainty violated), ``not resolved`` (within the uncertainty, or no
uncertainty can be given), ``info``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Dict, List, Optional, Sequence

import numpy as np

from .ensemble import EnsembleSeries, aggregate_series
from .errors import DrumpostError
from .plateau import Plateau, ensemble_plateau, plateau_estimate
from .series import Series
from .significance import (
    CONFIDENCE,
    MIN_FRAMES,
    Comparison,
    Estimate,
    compare,
    ensemble_mean,
    time_average,
)
from .stages import Stages, detect_stages

__all__ = [
    "Check",
    "Group",
    "MemberFindings",
    "GroupFindings",
    "qualitative_checks",
    "group_findings",
    "groups_of",
]


@dataclass
class Check:
    name: str
    run: str
    passed: Optional[bool]  # None: informative or not resolved
    value: str
    criterion: str
    resolved: bool = True  # False with passed None: "not resolved"

    @property
    def result(self) -> str:
        if self.passed is None:
            return "info" if self.resolved else "not resolved"
        return "pass" if self.passed else "FAIL"

    def as_dict(self) -> Dict[str, object]:
        return {
            "check": self.name,
            "run": self.run,
            "result": self.result,
            "value": self.value,
            "criterion": self.criterion,
        }


@dataclass
class Group:
    """One setting: ``members`` are one run or an ensemble's runs (same output schedule)."""

    label: str
    members: List[Series]
    stages: Optional[List[Optional[Stages]]] = None  # per member; detected when None


def groups_of(
    runs: Sequence[Series], stages: Optional[Sequence[Optional[Stages]]] = None
) -> List[Group]:
    """Every run its own group."""
    return [
        Group(r.label, [r], None if stages is None else [stages[k]]) for k, r in enumerate(runs)
    ]


@dataclass
class MemberFindings:
    label: str
    x: np.ndarray
    S: np.ndarray
    stages: Optional[Stages]
    plateau: Optional[Plateau] = None
    fast_share: Optional[Estimate] = None
    fast: Optional[Comparison] = None
    competition: Optional[Comparison] = None  # competition mean vs plateau mean
    notes: Dict[str, str] = field(default_factory=dict)  # why a value is missing
    xlabel: str = ""  # what x is: revolutions, time (s) or step


@dataclass
class GroupFindings:
    label: str
    members: List[MemberFindings]
    plateau: Optional[Plateau] = None
    fast_share: Optional[Estimate] = None
    competition: Optional[Estimate] = None  # ensemble mean of the member differences
    series: Optional[EnsembleSeries] = None  # S(t) across the members (ensembles)
    notes: Dict[str, str] = field(default_factory=dict)

    @property
    def ensemble(self) -> bool:
        return len(self.members) > 1


def _clean(run: Series):
    x, _ = run.x()
    S = run.array("S")
    ok = np.isfinite(x) & np.isfinite(S)
    return x[ok], S[ok]


def _member(run: Series, stages: Optional[Stages], confidence: float) -> MemberFindings:
    x, S = _clean(run)
    st = stages if stages is not None else detect_stages(x, S)
    m = MemberFindings(run.label, x, S, st, xlabel=run.x()[1])
    if st is None:
        m.notes["stages"] = f"{S.size} frames with S (>= 5 for the stage rule)"
        return m
    try:
        m.plateau = plateau_estimate(x, S, st)
    except DrumpostError as exc:
        m.notes["plateau"] = str(exc)
        return m
    P = m.plateau.estimate
    drop = st.S0 - P.mean
    j1 = min(int(np.searchsorted(x, st.x_fast_end)), S.size - 1)
    if drop > 0:
        q = (st.S0 - float(S[j1])) / drop
        se = math.sqrt(P.spread**2 + (q * P.se) ** 2) / drop
        m.fast_share = Estimate(q, se, P.dof, P.n, "derived", warning=P.warning)
        m.fast = compare(m.fast_share, Estimate.exact(0.5), confidence)
    else:
        m.notes["fast fall"] = f"no drop: S0 {st.S0:.4f} <= plateau {P.mean:.4f}"
    comp = (x >= st.x_fast_end) & (x < st.x_steady_start)
    if comp.sum() >= MIN_FRAMES:
        m.competition = compare(_trend_mean(x[comp], S[comp]), P, confidence)
    else:
        m.notes["competition"] = (
            f"competition stage [{st.x_fast_end:.3g}, "
            f"{st.x_steady_start:.3g}) holds {int(comp.sum())} frames "
            f"(>= {MIN_FRAMES})"
        )
    return m


def _trend_mean(x: np.ndarray, y: np.ndarray) -> Estimate:
    """Mean of a stage with a trend: the SE is that of the time average of the residuals about
    a straight-line fit (the trend itself is not noise)."""
    r = y - np.polyval(np.polyfit(x, y, 1), x)
    e = time_average(r)
    return replace(e, mean=float(np.mean(y)), spread=float(np.std(y)))


def group_findings(group: Group, confidence: float = CONFIDENCE) -> GroupFindings:
    """Member findings and, for ensembles, the ensemble values (module docstring)."""
    sts = group.stages or [None] * len(group.members)
    members = [_member(r, s, confidence) for r, s in zip(group.members, sts)]
    g = GroupFindings(group.label, members)
    if not g.ensemble:
        g.plateau = members[0].plateau
        g.fast_share = members[0].fast_share
        return g
    g.series = _aggregate(group)  # ScheduleMismatchError: not an ensemble, refused
    try:
        g.plateau = ensemble_plateau(list(g.series.members), g.series.x, g.series.values)
    except DrumpostError as exc:
        g.notes["plateau"] = str(exc)
    shares = [m.fast_share.mean for m in members if m.fast_share is not None]
    if len(shares) >= 2:
        g.fast_share = ensemble_mean(shares)
    diffs = [m.competition.difference for m in members if m.competition is not None]
    if len(diffs) >= 2:
        g.competition = ensemble_mean(diffs)
    return g


def _aggregate(group: Group) -> EnsembleSeries:
    return aggregate_series(
        [r.label for r in group.members],
        [r.array("step") for r in group.members],
        [r.array("S") for r in group.members],
        x=[r.x()[0] for r in group.members],
    )


# --- checks ------------------------------------------------------------------------------------


_UNITS = {"revolutions": "rev", "time (s)": "s", "step": "steps"}


def _expect(label: str) -> int:
    """Direction the paper finds for the competition stage: +1 dry falls further, -1 wet rises."""
    low = label.lower()
    return 1 if "dry" in low else -1 if "wet" in low else 0


def _verdict(c: Comparison, want: int) -> Dict[str, object]:
    """pass/FAIL/not resolved of a comparison whose expected sign is ``want`` (0: info)."""
    if want == 0:
        return {"passed": None, "resolved": True}
    if not c.resolved:
        return {"passed": None, "resolved": False}
    return {"passed": c.sign == want, "resolved": True}


def _frac(members: List[MemberFindings], ok) -> str:
    return f"{sum(1 for m in members if ok(m))}/{len(members)} members"


def _fast_ok(m: MemberFindings) -> bool:
    return m.fast is not None and m.fast.sign > 0 and _first_half(m)


def _check_s0(g: GroupFindings, tol: float) -> Check:
    crit = f"abs(S0 - 0.5) <= {tol} (fully separated start, 1:1 volumes)"
    s0 = [float(m.S[0]) for m in g.members if m.S.size]
    ok = [abs(v - 0.5) <= tol for v in s0]
    if not g.ensemble:
        return Check(
            "S0", g.label, bool(ok and ok[0]), f"S0 = {s0[0]:.4f}" if s0 else "no frames", crit
        )
    return Check(
        "S0",
        g.label,
        bool(ok) and all(ok),
        f"S0 {min(s0):.4f}..{max(s0):.4f}; {sum(ok)}/{len(g.members)} members within",
        crit,
    )


def _first_half(m: MemberFindings) -> bool:
    return m.stages is not None and m.stages.x_fast_end <= m.x[0] + 0.5 * (m.x[-1] - m.x[0])


def _late(g: GroupFindings, late: List[str]) -> bool:
    """The fast stage ends after the first half: one run's, or the ensemble-mean curve's."""
    if not g.ensemble:
        return bool(late)
    st = g.plateau.stages if g.plateau is not None else None
    if st is None:
        return len(late) > len(g.members) / 2
    x = g.series.x
    return st.x_fast_end > x[0] + 0.5 * (x[-1] - x[0])


def _check_fast(g: GroupFindings) -> Check:
    crit = "> 50 % of S0 - P removed in the fast stage (resolved), ending in the first half"
    ms = g.members
    ends = [m.stages.x_fast_end for m in ms if m.stages is not None]
    where = f"fast stage ends at {min(ends):.3g}" + (f"..{max(ends):.3g}" if g.ensemble else "")
    late = [m.label for m in ms if m.stages is not None and not _first_half(m)]
    if g.ensemble and late:
        where += f" ({len(late)}/{len(ms)} members after the first half of the record)"
    if _late(g, late):
        return Check("fast fall", g.label, False, f"{where}: after the first half", crit)
    if g.fast_share is None:
        notes = [v for m in ms for v in m.notes.values()]
        no_drop = any("no drop" in v for v in notes)
        return Check(
            "fast fall",
            g.label,
            False if no_drop else None,
            f"{where}; {notes[0] if notes else 'no plateau'}",
            crit,
            resolved=no_drop,
        )
    q = g.fast_share
    c = compare(q, Estimate.exact(0.5))
    value = (
        f"{where}, removes {q.mean:.1%} ± {q.se:.1%} (SE) of the drop; share - 0.5: "
        f"{c.confidence:.0%} CI [{c.low:+.3f}, {c.high:+.3f}]"
    )
    if g.ensemble:
        value += f"; {_frac(ms, _fast_ok)} pass alone"
    return Check("fast fall", g.label, value=value, criterion=crit, **_verdict(c, 1))


def _check_plateau(g: GroupFindings) -> Check:
    crit = "steady state reached (stays in the band over the final window); P ± SE over window"
    if g.plateau is None:
        why = g.notes.get("plateau") or next(iter(g.members[0].notes.values()), "no plateau")
        steady = all(m.stages is not None and m.stages.steady_reached for m in g.members)
        return Check("plateau", g.label, steady, f"no plateau mean: {why}", crit)
    P, w = g.plateau.estimate, g.plateau.window
    value = f"P = {P.text()} over {w.text(_UNITS.get(g.members[0].xlabel, ''))}"
    if P.kind == "time average":
        value += f", τ = {P.tau:.1f} frames, frame fluctuation {P.spread:.3f}"
    else:
        value += (
            f", member spread {P.spread:.3f}; steady: "
            f"{_frac(g.members, lambda m: bool(m.stages and m.stages.steady_reached))}"
        )
    if P.warning:
        value += f" (warning: {P.warning})"
    return Check("plateau", g.label, w.steady_reached, value, crit)


def _check_competition(g: GroupFindings) -> Check:
    want = _expect(g.label)
    crit = {
        1: "paper: dry falls further after the fast stage: mean S over [x1, x2) > P",
        -1: "paper: wet rises slightly after the fast stage: mean S over [x1, x2) < P",
        0: "mean S over [x1, x2) against P (paper: dry falls further, wet rises)",
    }[want]
    if g.ensemble:
        if g.competition is None:
            return Check(
                "competition stage",
                g.label,
                None,
                "fewer than 2 members with a competition stage of >= 5 frames",
                crit,
                resolved=want == 0,
            )
        c = compare(g.competition, Estimate.exact(0.0))
        frac = _frac(
            g.members, lambda m: m.competition is not None and m.competition.sign == (want or 1)
        )
        value = (
            f"mean over members of (S[x1, x2) - P) = {c.text('S_comp', 'P')}; "
            f"{frac} {'show it alone' if want else 'resolved above P'}"
        )
        return Check("competition stage", g.label, value=value, criterion=crit, **_verdict(c, want))
    m = g.members[0]
    if m.competition is None:
        why = m.notes.get("competition") or next(iter(m.notes.values()), "no plateau")
        return Check("competition stage", g.label, None, why, crit, resolved=want == 0)
    return Check(
        "competition stage",
        g.label,
        value=m.competition.text("S_comp", "P"),
        criterion=crit,
        **_verdict(m.competition, want),
    )


def _check_wet_dry(dry: GroupFindings, wet: GroupFindings) -> Check:
    crit = "plateau S_wet < S_dry (paper Fig. 6), resolved at 95 %"
    run = f"{dry.label} vs {wet.label}"
    if dry.plateau is None or wet.plateau is None:
        return Check(
            "wet < dry",
            run,
            None,
            "a plateau mean is missing (see 'plateau')",
            crit,
            resolved=False,
        )
    c = compare(wet.plateau.estimate, dry.plateau.estimate)
    value = f"S_wet = {c.a.text()}, S_dry = {c.b.text()}; {c.text('S_wet', 'S_dry')}"
    if dry.ensemble or wet.ensemble:
        pw = [m.plateau.estimate.mean for m in wet.members if m.plateau]
        pd = [m.plateau.estimate.mean for m in dry.members if m.plateau]
        below = sum(1 for a in pw for b in pd if a < b)
        value += f"; S_wet < S_dry in {below}/{len(pw) * len(pd)} member pairs"
    else:
        value += (
            "; one run each: the SE is that of the two time averages, without the variability "
            "between insertion seeds (ensembles: --group)"
        )
    if c.warnings:
        value += f" (warning: {c.warnings[0]})"
    return Check("wet < dry", run, value=value, criterion=crit, **_verdict(c, -1))


def paper_checks(groups: Sequence[Group], tol_s0: float = 0.05, confidence: float = CONFIDENCE):
    """(findings per group, checks) for the groups (module docstring)."""
    found = [group_findings(g, confidence) for g in groups]
    checks: List[Check] = []
    for g in found:
        if all(m.stages is None for m in g.members):
            checks.append(
                Check(
                    "enough frames",
                    g.label,
                    False,
                    f"{max(m.S.size for m in g.members)} frames",
                    ">= 5 frames for the stage rule",
                )
            )
            continue
        checks += [_check_s0(g, tol_s0), _check_fast(g), _check_plateau(g), _check_competition(g)]
    by = {}
    for g in found:
        for word in ("dry", "wet"):
            if word in g.label.lower() and word not in by:
                by[word] = g
    if "dry" in by and "wet" in by and by["dry"] is not by["wet"]:
        checks.append(_check_wet_dry(by["dry"], by["wet"]))
    return found, checks


def qualitative_checks(
    runs: Sequence,
    tol_s0: float = 0.05,
    stages: Optional[Sequence[Optional[Stages]]] = None,
    confidence: float = CONFIDENCE,
) -> List[Check]:
    """Checks of runs (each its own group) or of :class:`Group` objects."""
    groups = (
        list(runs) if runs and all(isinstance(r, Group) for r in runs) else groups_of(runs, stages)
    )
    return paper_checks(groups, tol_s0, confidence)[1]
