"""Compare S(revolutions) of runs with reference curves and with the paper's qualitative findings.

Reference CSV (a user's digitized curve, e.g. of Chou et al. 2010; none is shipped): a header line
with at least the columns ``revolutions,S``; optional ``S_err``; lines starting with ``#`` are
comments (put the source there).

Metrics against a reference: RMS of (S_run - S_ref) at the reference abscissae inside the run's
range (run linearly interpolated); plateau difference S_ss,run - S_ss,ref (plateaus by
:mod:`drumpost.stages`); the start of the steady state of both.

Qualitative checks (Gao et al. 2011, section 4, Fig. 6):

- ``S0``: the first S is within ``tol_s0`` (0.05) of 0.5 (fully separated, 1:1 volume ratio);
- ``fast fall``: the fast-mixing stage removes at least half of the total drop S0 - S_ss, and
  ends in the first half of the record;
- ``plateau``: the steady state is reached (stages rule);
- ``wet < dry`` (when a dry and a wet run are given): S_ss,wet < S_ss,dry;
- informative, not pass/fail: dry shows a further slow fall after the fast stage, wet a slight rise.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np

from .errors import DrumpostError, PathLike
from .series import Series
from .stages import Stages, detect_stages

__all__ = ["Check", "read_reference", "compare_to_reference", "qualitative_checks"]


@dataclass
class Check:
    name: str
    run: str
    passed: Optional[bool]  # None = informative only
    value: str
    criterion: str

    def as_dict(self) -> Dict[str, object]:
        return {"check": self.name, "run": self.run,
                "result": {True: "pass", False: "FAIL", None: "info"}[self.passed],
                "value": self.value, "criterion": self.criterion}


def read_reference(path: PathLike) -> Dict[str, np.ndarray]:
    """Read a reference CSV (columns documented above)."""
    p = Path(path)
    try:
        lines = [ln for ln in p.read_text().splitlines() if ln.strip() and
                 not ln.lstrip().startswith("#")]
    except OSError as exc:
        raise DrumpostError(f"cannot read reference CSV {p}: {exc.strerror}") from None
    if not lines:
        raise DrumpostError(f"{p}: reference CSV is empty")
    head = [h.strip() for h in lines[0].split(",")]
    for need in ("revolutions", "S"):
        if need not in head:
            raise DrumpostError(f"{p}: reference CSV needs the columns 'revolutions,S' "
                                f"(optional 'S_err'); header is {lines[0]!r}")
    cols: Dict[str, List[float]] = {h: [] for h in head}
    for k, ln in enumerate(lines[1:], start=2):
        vals = [v.strip() for v in ln.split(",")]
        if len(vals) != len(head):
            raise DrumpostError(f"{p}: data line {k} has {len(vals)} fields, header {len(head)}")
        for h, v in zip(head, vals):
            try:
                cols[h].append(float(v) if v else np.nan)
            except ValueError:
                if h in ("revolutions", "S", "S_err"):
                    raise DrumpostError(f"{p}: data line {k}: '{v}' in column {h} is not a "
                                        "number") from None
                cols[h].append(np.nan)
    out = {h: np.array(v) for h, v in cols.items() if h in ("revolutions", "S", "S_err")}
    order = np.argsort(out["revolutions"])
    return {h: v[order] for h, v in out.items()}


def compare_to_reference(run: Series, ref: Dict[str, np.ndarray]) -> Dict[str, float]:
    x, lab = run.x()
    if lab != "revolutions":
        raise DrumpostError(f"run {run.label}: revolutions are unknown (give --rpm or a log with "
                            "the rotation period) so it cannot be compared with a reference")
    S = run.array("S")
    xr, Sr = ref["revolutions"], ref["S"]
    inside = (xr >= x.min()) & (xr <= x.max())
    out: Dict[str, float] = {"n_compared": int(inside.sum())}
    out["rms_difference"] = float(np.sqrt(np.mean((np.interp(xr[inside], x, S) - Sr[inside]) ** 2))
                                  ) if inside.any() else float("nan")
    st_run, st_ref = detect_stages(x, S), detect_stages(xr, Sr)
    out["plateau_run"] = st_run.S_steady if st_run else float("nan")
    out["plateau_reference"] = st_ref.S_steady if st_ref else float("nan")
    out["plateau_difference"] = out["plateau_run"] - out["plateau_reference"]
    out["steady_start_run"] = st_run.x_steady_start if st_run else float("nan")
    out["steady_start_reference"] = st_ref.x_steady_start if st_ref else float("nan")
    return out


def _is(label: str, word: str) -> bool:
    return word in label.lower()


def qualitative_checks(runs: Sequence[Series], tol_s0: float = 0.05,
                       stages: Optional[Sequence[Optional[Stages]]] = None) -> List[Check]:
    checks: List[Check] = []
    found: Dict[str, Stages] = {}
    for k, run in enumerate(runs):
        x, _ = run.x()
        S = run.array("S")
        st = stages[k] if stages is not None else detect_stages(x, S)
        if st is None:
            checks.append(Check("enough frames", run.label, False, f"{S.size} frames",
                                ">= 5 frames for the stage rule"))
            continue
        checks.append(Check("S0", run.label, abs(st.S0 - 0.5) <= tol_s0, f"S0 = {st.S0:.4f}",
                            f"abs(S0 - 0.5) <= {tol_s0} (fully separated start, 1:1 volumes)"))
        drop = st.S0 - st.S_steady
        j1 = int(np.searchsorted(x, st.x_fast_end))
        fast_drop = st.S0 - float(S[min(j1, S.size - 1)])
        half = x[0] + 0.5 * (x[-1] - x[0])
        ok = drop > 0 and fast_drop >= 0.5 * drop and st.x_fast_end <= half
        checks.append(Check("fast fall", run.label, bool(ok),
                            f"fast stage ends at {st.x_fast_end:.3g}, removes "
                            f"{(fast_drop / drop if drop > 0 else float('nan')):.0%} of the drop",
                            ">= 50 % of S0 - S_ss in the fast stage, ending in the first half"))
        checks.append(Check("plateau", run.label, st.steady_reached,
                            f"S_ss = {st.S_steady:.4f} +/- {st.band:.3f} from "
                            f"{st.x_steady_start:.3g}", "stays in the band over the final "
                            "window"))
        checks.append(Check("competition stage", run.label, None,
                            f"further fall {st.fall_in_competition:.3f}, rise "
                            f"{st.rise_in_competition:.3f}",
                            "the paper: dry falls slowly further, wet rises slightly"))
        for word in ("dry", "wet"):
            if _is(run.label, word) and word not in found:
                found[word] = st
    if "dry" in found and "wet" in found:
        d, w = found["dry"].S_steady, found["wet"].S_steady
        checks.append(Check("wet < dry", "dry vs wet", w < d, f"S_wet = {w:.4f}, S_dry = {d:.4f}",
                            "steady S_wet < S_dry (Gao et al. 2011, Fig. 6)"))
    return checks
