"""Compare S(revolutions) of runs with reference curves and with the paper's qualitative findings.

Reference CSV (a user's digitized curve, e.g. of Chou et al. 2010; none is shipped): a header line
with at least the columns ``revolutions,S``; optional ``S_err``; lines starting with ``#`` are
comments (put the source there).

Metrics against a reference: RMS of (S_run - S_ref) at the reference abscissae inside the run's
range (run linearly interpolated); plateau difference S_ss,run - S_ss,ref (plateaus by
:mod:`drumpost.stages`); the start of the steady state of both.

The paper's qualitative findings (S0, fast fall, plateau, competition stage, wet < dry) are
checked by :mod:`drumpost.findings` (re-exported here), every comparison by the rule of
:mod:`drumpost.significance`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Dict, List

import numpy as np

from .errors import DrumpostError, PathLike
from .findings import Check, Group, paper_checks, qualitative_checks
from .series import Series
from .stages import detect_stages

__all__ = [
    "Check",
    "Group",
    "read_reference",
    "compare_to_reference",
    "qualitative_checks",
    "paper_checks",
]


def read_reference(path: PathLike) -> Dict[str, np.ndarray]:
    """Read a reference CSV (columns documented above)."""
    p = Path(path)
    try:
        lines = [
            ln
            for ln in p.read_text().splitlines()
            if ln.strip() and not ln.lstrip().startswith("#")
        ]
    except OSError as exc:
        raise DrumpostError(f"cannot read reference CSV {p}: {exc.strerror}") from None
    if not lines:
        raise DrumpostError(f"{p}: reference CSV is empty")
    head = [h.strip() for h in lines[0].split(",")]
    for need in ("revolutions", "S"):
        if need not in head:
            raise DrumpostError(
                f"{p}: reference CSV needs the columns 'revolutions,S' "
                f"(optional 'S_err'); header is {lines[0]!r}"
            )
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
                    raise DrumpostError(
                        f"{p}: data line {k}: '{v}' in column {h} is not a number"
                    ) from None
                cols[h].append(np.nan)
    out = {h: np.array(v) for h, v in cols.items() if h in ("revolutions", "S", "S_err")}
    order = np.argsort(out["revolutions"])
    return {h: v[order] for h, v in out.items()}


def compare_to_reference(run: Series, ref: Dict[str, np.ndarray]) -> Dict[str, float]:
    x, lab = run.x()
    if lab != "revolutions":
        raise DrumpostError(
            f"run {run.label}: revolutions are unknown (give --rpm or a log with "
            "the rotation period) so it cannot be compared with a reference"
        )
    S = run.array("S")
    xr, Sr = ref["revolutions"], ref["S"]
    inside = (xr >= x.min()) & (xr <= x.max())
    out: Dict[str, float] = {"n_compared": int(inside.sum())}
    out["rms_difference"] = (
        float(np.sqrt(np.mean((np.interp(xr[inside], x, S) - Sr[inside]) ** 2)))
        if inside.any()
        else float("nan")
    )
    st_run, st_ref = detect_stages(x, S), detect_stages(xr, Sr)
    out["plateau_run"] = st_run.S_steady if st_run else float("nan")
    out["plateau_reference"] = st_ref.S_steady if st_ref else float("nan")
    out["plateau_difference"] = out["plateau_run"] - out["plateau_reference"]
    out["steady_start_run"] = st_run.x_steady_start if st_run else float("nan")
    out["steady_start_reference"] = st_ref.x_steady_start if st_ref else float("nan")
    return out
