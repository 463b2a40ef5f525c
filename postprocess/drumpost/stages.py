"""The three mixing stages of S(t) (Gao et al. 2011, section 4: fast mixing, competition, steady
state).

Rule (documented in docs/postprocessing.md; all thresholds are options):

1. S is smoothed with a centred moving average over ``window`` points (shrinking at the ends).
2. Plateau: S_ss = median of the raw S over the final ``tail`` fraction of the x range (at least
   3 points); noise = standard deviation of the raw S there; band = max(``band_min``, 3 noise).
3. End of fast mixing x1: after the steepest fall of the smoothed curve (largest -dS/dx, searched
   where the smoothing window is complete: at the ends it shrinks to the raw frame noise), the
   first point where -dS/dx falls below ``slope_fraction`` (0.25) of that peak.
4. Start of the steady state x2: the first point from which the smoothed S stays within
   S_ss +/- band to the end (and not before x1).
5. The competition stage is [x1, x2). Its character: ``fall`` = S(x1) - S_ss (the slower decrease
   of the dry case) and ``rise`` = S_ss - min S over [x1, end] (the slight increase of the wet
   case), both from the smoothed curve.
6. The steady state counts as reached when x2 lies before the final window starts, i.e. the
   curve stays in the band for at least the whole ``tail`` window.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Dict, Optional

import numpy as np

from .errors import OptionError

__all__ = ["Stages", "detect_stages", "smooth"]


def smooth(y: np.ndarray, window: int) -> np.ndarray:
    """Centred moving average; the window shrinks symmetrically at the ends."""
    if window < 1:
        raise OptionError(f"smoothing window must be >= 1 point, got {window}")
    n = y.size
    half = window // 2
    c = np.concatenate([[0.0], np.cumsum(y)])
    i = np.arange(n)
    h = np.minimum(np.minimum(i, n - 1 - i), half)
    return (c[i + h + 1] - c[i - h]) / (2 * h + 1)


@dataclass
class Stages:
    S0: float
    S_steady: float
    band: float
    x_fast_end: float
    x_steady_start: float
    steady_reached: bool
    fall_in_competition: float
    rise_in_competition: float
    max_fall_rate: float

    def as_dict(self) -> Dict[str, float]:
        return asdict(self)


def detect_stages(
    x: np.ndarray,
    S: np.ndarray,
    window: int = 5,
    tail: float = 0.2,
    band_min: float = 0.01,
    slope_fraction: float = 0.25,
) -> Optional[Stages]:
    """Apply the rule above; None when there are fewer than 5 points."""
    x = np.asarray(x, dtype=float)
    S = np.asarray(S, dtype=float)
    ok = np.isfinite(x) & np.isfinite(S)
    x, S = x[ok], S[ok]
    if x.size < 5:
        return None
    if np.any(np.diff(x) <= 0):
        order = np.argsort(x, kind="stable")
        x, S = x[order], S[order]
        keep = np.concatenate([[True], np.diff(x) > 0])
        x, S = x[keep], S[keep]
        if x.size < 5:
            return None
    if not 0 < tail < 1:
        raise OptionError(f"tail fraction must be in (0, 1), got {tail}")
    if not 0 < slope_fraction < 1:
        raise OptionError(f"slope fraction must be in (0, 1), got {slope_fraction}")
    s = smooth(S, window)
    x_tail = x[-1] - tail * (x[-1] - x[0])
    tail_idx = np.nonzero(x >= x_tail)[0]
    if tail_idx.size < 3:
        tail_idx = np.arange(x.size - 3, x.size)
    S_ss = float(np.median(S[tail_idx]))
    band = max(band_min, 3.0 * float(np.std(S[tail_idx])))
    rate = -np.gradient(s, x)
    # steepest fall among the points with the whole smoothing window (rule 3)
    half = window // 2
    inner = slice(half, x.size - half) if x.size > 2 * half + 2 else slice(0, x.size)
    j_peak = inner.start + int(np.argmax(rate[inner]))
    peak = float(rate[j_peak])
    after = np.nonzero(rate[j_peak:] < slope_fraction * peak)[0]
    j1 = j_peak + int(after[0]) if after.size else x.size - 1
    outside = np.nonzero(np.abs(s - S_ss) > band)[0]
    j2 = int(outside[-1]) + 1 if outside.size else 0
    j2 = min(max(j2, j1), x.size - 1)
    return Stages(
        S0=float(S[0]),
        S_steady=S_ss,
        band=band,
        x_fast_end=float(x[j1]),
        x_steady_start=float(x[j2]),
        steady_reached=bool(j2 < tail_idx[0]) or j2 == 0,
        fall_in_competition=float(s[j1] - S_ss),
        rise_in_competition=float(S_ss - np.min(s[j1:])),
        max_fall_rate=peak,
    )
