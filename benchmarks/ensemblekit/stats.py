"""Ensemble statistics of S(t): the one place the aggregation and the significance rule live.

    mean S(t), SE(t) = sd(t) / sqrt(n)   over the members of a setting (sample sd, n - 1)
    z(t) = |mean S(t) - mean S_ref(t)| / SE_ref(t)       error in reference standard errors
    z_rms = sqrt(mean_t z(t)^2)                          over the output times with SE_ref > 0

Rule: a setting is "within one standard error of the reference" iff z_rms <= 1 (and, reported
with it, |steady S - steady S_ref| <= SE_ref of the steady S). Two independent ensembles of the
same setting give z_rms ~ sqrt(1 + SE^2/SE_ref^2) ~ 1.4 on average (the difference of two means
carries both errors), so the rule is strict; z_comb (difference in its own combined standard
error) is reported next to it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class EnsembleCurve:
    grid: np.ndarray       # revolutions
    mean: np.ndarray
    se: np.ndarray         # NaN where n < 2
    n: int


def aggregate_curves(curves: list[np.ndarray], grid: np.ndarray) -> EnsembleCurve:
    """Mean and standard error across members of S(t) curves ((revolutions, S) rows), each
    interpolated onto `grid` (members of different dt write frames at slightly different
    revolutions); grid points outside a member's range are NaN for it."""
    if not curves:
        return EnsembleCurve(grid, np.full(grid.shape, np.nan), np.full(grid.shape, np.nan), 0)
    vals = np.vstack([np.interp(grid, c[:, 0], c[:, 1], left=np.nan, right=np.nan) for c in curves])
    n = np.sum(np.isfinite(vals), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.nanmean(vals, axis=0) if len(curves) else np.nan
        sd = np.nanstd(vals, axis=0, ddof=1) if len(curves) > 1 else np.full(grid.shape, np.nan)
        se = np.where(n > 1, sd / np.sqrt(np.maximum(n, 1)), np.nan)
    return EnsembleCurve(grid, mean, se, len(curves))


def mean_se(values: list[float]) -> tuple[float, float]:
    """Mean and standard error of member values (SE NaN for fewer than 2)."""
    v = np.asarray([x for x in values if np.isfinite(x)], dtype=float)
    if v.size == 0:
        return float("nan"), float("nan")
    se = float(np.std(v, ddof=1) / np.sqrt(v.size)) if v.size > 1 else float("nan")
    return float(v.mean()), se


@dataclass
class Comparison:
    z: np.ndarray          # per grid point
    z_rms: float           # in reference standard errors
    z_comb_rms: float      # in the combined standard error of the difference
    within: bool           # the rule: z_rms <= 1


def compare_to_reference(c: EnsembleCurve, ref: EnsembleCurve) -> Comparison:
    ok = np.isfinite(c.mean) & np.isfinite(ref.mean) & np.isfinite(ref.se) & (ref.se > 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        z = np.abs(c.mean - ref.mean) / ref.se
        se_c = np.where(np.isfinite(c.se), c.se, 0.0)
        zc = np.abs(c.mean - ref.mean) / np.sqrt(ref.se ** 2 + se_c ** 2)
    if not ok.any():
        return Comparison(z, float("nan"), float("nan"), False)
    z_rms = float(np.sqrt(np.mean(z[ok] ** 2)))
    return Comparison(z, z_rms, float(np.sqrt(np.mean(zc[ok] ** 2))), z_rms <= 1.0)
