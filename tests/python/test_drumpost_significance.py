"""The significance rule on synthetic series with known answers.

References independent of drumpost: scipy's Student t and Welch test, the analytic variance of
the mean of an AR(1) process, sigma^2/n (1 + rho)/(1 - rho), and binomial counting for the
coverage of confidence intervals. Every random draw uses a fixed RNG seed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from drumpost.errors import DrumpostError
from drumpost.significance import (
    NOT_RESOLVED,
    RESOLVED_GREATER,
    RESOLVED_LESS,
    Estimate,
    compare,
    ensemble_mean,
    integrated_autocorrelation_time,
    t_cdf,
    t_quantile,
    time_average,
)


def ar1(rng: np.random.Generator, n: int, rho: float, draws: int, sigma: float = 1.0) -> np.ndarray:
    """(draws, n) stationary AR(1) series with marginal standard deviation sigma."""
    e = rng.standard_normal((draws, n)) * sigma * math.sqrt(1 - rho**2)
    y = np.empty_like(e)
    y[:, 0] = rng.standard_normal(draws) * sigma
    for i in range(1, n):
        y[:, i] = rho * y[:, i - 1] + e[:, i]
    return y


def binomial_band(p: float, trials: int, z: float = 3.5) -> float:
    return z * math.sqrt(p * (1 - p) / trials)


@pytest.mark.parametrize("dof", [1, 2.5, 4, 9.3, 30, 200])
@pytest.mark.parametrize("p", [0.6, 0.9, 0.975, 0.995])
def test_t_quantile_matches_scipy(p, dof):
    assert t_quantile(p, dof) == pytest.approx(stats.t.ppf(p, dof), rel=1e-8)
    assert t_quantile(1 - p, dof) == pytest.approx(stats.t.ppf(1 - p, dof), rel=1e-8)
    assert t_cdf(1.7, dof) == pytest.approx(stats.t.cdf(1.7, dof), rel=1e-10)


def test_t_quantile_infinite_dof_is_the_normal_quantile():
    assert t_quantile(0.975, math.inf) == pytest.approx(stats.norm.ppf(0.975), rel=1e-9)


def test_white_noise_standard_error_is_sigma_over_root_n():
    rng = np.random.default_rng(20111)
    n, sigma = 400, 0.03
    est = [time_average(0.2 + sigma * rng.standard_normal(n)) for _ in range(300)]
    rms_se = math.sqrt(np.mean([e.se**2 for e in est]))
    # per draw SE^2 has ~n/7 dof (relative sd ~ 0.19); over 300 draws 3.3 sigma ~ 4 %
    assert rms_se == pytest.approx(sigma / math.sqrt(n), rel=0.05)
    assert np.median([e.tau for e in est]) == pytest.approx(0.5, abs=0.05)
    assert all(e.warning is None for e in est)


@pytest.mark.parametrize("rho", [0.5, 0.8])
def test_ar1_standard_error_matches_the_analytic_variance_of_the_mean(rho):
    rng = np.random.default_rng(7 + int(10 * rho))
    n, sigma = 1000, 0.02
    Y = 0.25 + ar1(rng, n, rho, 300, sigma)
    est = [time_average(y) for y in Y]
    analytic = sigma * math.sqrt((1 + rho) / (1 - rho) / n)
    # the test's own draws follow the analytic value (checks the generator)
    assert float(np.std(Y.mean(axis=1))) == pytest.approx(analytic, rel=0.15)
    rms_se = math.sqrt(np.mean([e.se**2 for e in est]))
    # SE^2 per draw has ~n/(2M+1) ~ 20 dof at rho 0.8: over 300 draws 3 sigma ~ 5 % on SE^2,
    # 2.5 % on SE; allowed 6 % for the remaining O((M/n)^2) bias of the window estimate
    assert rms_se == pytest.approx(analytic, rel=0.06)
    tau = 0.5 * (1 + rho) / (1 - rho)
    assert np.median([e.tau for e in est]) == pytest.approx(tau, rel=0.1)


def test_ar1_time_average_interval_covers_the_true_mean_95_percent():
    rng = np.random.default_rng(2011)
    draws = 600
    Y = 0.21 + ar1(rng, 300, 0.6, draws, 0.02)
    covered = 0
    for y in Y:
        lo, hi = time_average(y).interval(0.95)
        covered += lo <= 0.21 <= hi
    assert abs(covered / draws - 0.95) <= binomial_band(0.95, draws)


def test_sokal_window_satisfies_its_rule():
    rng = np.random.default_rng(3)
    y = ar1(rng, 2000, 0.9, 1)[0]
    tau, M, found = integrated_autocorrelation_time(y, c=6.0)
    assert found and 6.0 * tau <= M and M < 1000
    assert tau == pytest.approx(0.5 * 1.9 / 0.1, rel=0.35)  # 9.5 frames, one draw


def test_too_short_series_is_refused_and_a_correlated_short_one_warns():
    with pytest.raises(DrumpostError, match="at least 5 frames"):
        time_average([0.2, 0.21, 0.22, 0.2])
    with pytest.raises(DrumpostError, match="non-finite"):
        time_average([0.2, np.nan, 0.22, 0.2, 0.21, 0.2])
    drift = np.linspace(0.3, 0.2, 40)  # a trend: correlation time beyond the series
    assert time_average(drift).warning is not None


def _est(mean: float, se: float, dof: float = 30.0) -> Estimate:
    return Estimate(mean, se, dof, 40, "time average")


def test_three_standard_errors_resolve_and_half_a_standard_error_does_not():
    se = 0.004
    comb = math.sqrt(2) * se
    lo = compare(_est(0.213, se), _est(0.213 + 3 * comb, se))
    assert (
        lo.verdict == RESOLVED_LESS and lo.describe("S_wet", "S_dry") == "resolved: S_wet < S_dry"
    )
    assert lo.difference == pytest.approx(-3 * comb) and lo.se == pytest.approx(comb)
    hi = compare(_est(0.213 + 3 * comb, se), _est(0.213, se))
    assert hi.verdict == RESOLVED_GREATER and hi.low > 0
    half = compare(_est(0.213, se), _est(0.213 + 0.5 * comb, se))
    assert half.verdict == NOT_RESOLVED and half.low < 0 < half.high
    assert half.describe("S_wet", "S_dry") == "not resolved"


def test_few_degrees_of_freedom_widen_the_interval():
    # 2.5 combined SE resolve with 29 dof each (Welch 58, t = 2.00) but not with 2 each
    # (Welch-Satterthwaite of two equal SE: 4 dof, t = 2.78)
    d = 2.5 * math.sqrt(2)
    assert compare(_est(0.0, 1.0, 29), _est(d, 1.0, 29)).verdict == RESOLVED_LESS
    c = compare(_est(0.0, 1.0, 2), _est(d, 1.0, 2))
    assert c.verdict == NOT_RESOLVED and c.dof == pytest.approx(4.0)


def test_comparison_with_an_exact_threshold_uses_one_side_only():
    c = compare(_est(0.6, 0.03, 9), Estimate.exact(0.5))
    assert c.se == pytest.approx(0.03) and c.dof == pytest.approx(9)
    assert c.low == pytest.approx(0.1 - stats.t.ppf(0.975, 9) * 0.03)


def test_ensemble_comparison_agrees_with_the_welch_t_test():
    rng = np.random.default_rng(11)
    a = 0.213 + 0.006 * rng.standard_normal(4)
    b = 0.225 + 0.012 * rng.standard_normal(7)
    c = compare(ensemble_mean(a), ensemble_mean(b))
    ref = stats.ttest_ind(a, b, equal_var=False)
    assert c.difference / c.se == pytest.approx(ref.statistic, rel=1e-10)
    p = 2 * (1 - stats.t.cdf(abs(ref.statistic), c.dof))
    assert p == pytest.approx(ref.pvalue, rel=1e-8)  # so c.dof is the Welch dof
    assert c.resolved == (ref.pvalue < 0.05)


def test_ensemble_interval_covers_the_true_mean_95_percent():
    rng = np.random.default_rng(4053)
    trials, k = 4000, 4
    V = 0.24 + 0.01 * rng.standard_normal((trials, k))
    covered = sum(lo <= 0.24 <= hi for lo, hi in (ensemble_mean(v).interval() for v in V))
    assert abs(covered / trials - 0.95) <= binomial_band(0.95, trials)


def test_welch_interval_covers_the_true_difference_95_percent():
    rng = np.random.default_rng(99)
    trials = 2000
    A = 0.21 + 0.004 * rng.standard_normal((trials, 3))
    B = 0.25 + 0.012 * rng.standard_normal((trials, 6))
    covered = 0
    for a, b in zip(A, B):
        c = compare(ensemble_mean(a), ensemble_mean(b))
        covered += c.low <= -0.04 <= c.high
    assert abs(covered / trials - 0.95) <= binomial_band(0.95, trials)


def test_ensemble_of_one_member_is_refused():
    with pytest.raises(DrumpostError, match="at least 2 members"):
        ensemble_mean([0.2])


def test_overlapping_fluctuation_bands_can_still_resolve_the_plateau_means():
    # two plateaus 0.213 and 0.258 with frame noise 0.02 (band +/- 3 sigma = 0.06, overlapping)
    rng = np.random.default_rng(5)
    wet = 0.213 + ar1(rng, 60, 0.5, 1, 0.02)[0]
    dry = 0.258 + ar1(rng, 60, 0.5, 1, 0.02)[0]
    assert 0.213 + 0.06 > 0.258 - 0.06
    c = compare(time_average(wet), time_average(dry))
    assert c.verdict == RESOLVED_LESS
    assert c.low <= -0.045 <= c.high


def test_calibration_benchmark_runs_and_prints_its_tables(capsys):
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "benchmarks" / "significance_calibration.py"
    spec = importlib.util.spec_from_file_location("significance_calibration", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert mod.main(["--draws", "10"]) == 0
    out = capsys.readouterr().out
    assert "| 1000 | 0.8 |" in out and "Welch difference" in out
