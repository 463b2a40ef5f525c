"""The S(t) part of the ensemble study's "within the noise" rule
(benchmarks/ensemblekit/stats.py, permutation_null): the p of a setting's z_rms is the share of
the splits of its and the reference's members whose z_rms is at least the observed one. When
the setting does not matter (both ensembles drawn from one distribution, frames correlated as
a drum's S(t) is) p is uniform, so the rule rejects such a setting in about 5 % of studies;
a systematic shift of S(t) by a few member spreads is rejected almost always."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "benchmarks"))

from ensemblekit.stats import P_NOISE, permutation_null, z_null  # noqa: E402

FRAMES = 60


def _members(rng: np.random.Generator, k: int, shift: float = 0.0, rho: float = 0.9):
    """k member curves: AR(1) noise of unit spread with lag-one correlation rho, plus shift."""
    e = rng.standard_normal((k, FRAMES)) * math.sqrt(1.0 - rho**2)
    y = np.empty_like(e)
    y[:, 0] = rng.standard_normal(k)
    for t in range(1, FRAMES):
        y[:, t] = rho * y[:, t - 1] + e[:, t]
    return y + shift


def _p(ref: np.ndarray, other: np.ndarray) -> float:
    null = permutation_null(ref, other, np.ones(FRAMES, dtype=bool))
    return float(np.mean(null >= null[0] - 1e-12))


def test_a_setting_that_does_not_matter_is_rejected_in_about_five_percent_of_studies() -> None:
    rng = np.random.default_rng(7)
    studies = 200
    nulls = [
        permutation_null(_members(rng, 5), _members(rng, 5), np.ones(FRAMES, dtype=bool))
        for _ in range(studies)
    ]
    p = np.array([np.mean(n >= n[0] - 1e-12) for n in nulls])
    assert abs(np.mean(p < P_NOISE) - 0.05) < 3.0 * math.sqrt(0.05 * 0.95 / studies)
    # a fixed threshold at the expected value z_null = 2 (stats.z_null) would reject such a
    # setting in a large share of studies
    assert np.mean([n[0] > z_null(5, 5) for n in nulls]) > 0.2


def test_a_shift_of_two_member_spreads_is_rejected_almost_always() -> None:
    rng = np.random.default_rng(11)
    p = np.array([_p(_members(rng, 5), _members(rng, 5, shift=2.0)) for _ in range(40)])
    assert np.mean(p < P_NOISE) > 0.9


def test_the_observed_split_comes_first_and_all_splits_are_enumerated() -> None:
    rng = np.random.default_rng(3)
    ref, other = _members(rng, 5), _members(rng, 5)
    null = permutation_null(ref, other, np.ones(FRAMES, dtype=bool))
    assert null.size == math.comb(10, 5)
    se = ref.std(axis=0, ddof=1) / math.sqrt(5)
    observed = math.sqrt(np.mean(((other.mean(0) - ref.mean(0)) / se) ** 2))
    assert null[0] == observed or abs(null[0] - observed) < 1e-12
