"""The scale fits of `studies trend` (studies/studies/scalefit.py) on synthetic findings folders
(test_ensemble_trend's helpers): per scale four members scattered symmetrically about a chosen
centre, so each scale's mean and SE are known in closed form; the expected fits, intervals,
chi^2 p-values and backtest z values are computed here from the weighted normal equations with
numpy and scipy.stats, not with the code under test."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import stats
from test_ensemble_trend import SE, SIGMA, SPREAD, write_config, write_findings

from studies import trend

D_LARGE = 0.004  # [m] the cases' large bead (cases/drum_common.in)
A, B = 0.42, -1.5  # S = A + B d_large / D: 0.27 at 40 mm, 0.408 at 500 mm
GAP = -0.05  # S_wet - S_dry
SCALES = [40.0, 60.0, 100.0, 150.0]
Z975 = stats.norm.ppf(0.975)


def se_of(spread: float) -> float:
    """SE of the mean of four members at spread * SPREAD."""
    return spread * float(np.std(SPREAD, ddof=1)) / 2.0


def line(d_mm: float, a: float = A, b: float = B) -> float:
    return a + b * D_LARGE / (d_mm / 1000.0)


def build(tmp_path: Path, scales, dry, wet=None, spreads=None, wet_spreads=None, core=None):
    """trend.build over studies s<D>: dry members dry[i] + spreads[i] SPREAD, wet members
    wet[i] (default dry[i] + GAP) + wet_spreads[i] SPREAD; core: (dry, wet) centres of the
    core contrast per scale, members at +- SIGMA SPREAD."""
    spreads = spreads or [SIGMA] * len(scales)
    wet_spreads = wet_spreads or spreads
    wet = wet or [c + GAP for c in dry]
    config = write_config(tmp_path / "studies.toml", scales)
    results = tmp_path / "results"
    for i, d in enumerate(scales):
        means = {"dry": dry[i] + spreads[i] * SPREAD, "wet": wet[i] + wet_spreads[i] * SPREAD}
        cc = None
        if core:
            cc = {c: core[i][j] + SIGMA * SPREAD for j, c in enumerate(("dry", "wet"))}
        write_findings(results, f"s{d:g}", means, core=cc)
    return trend.build([f"s{d:g}" for d in scales], config, results)


def fit(doc: dict, measure: str, model: str = "d/D") -> dict:
    (v,) = [f for f in doc["scale fits"]["fits"] if f["measure"] == measure and f["model"] == model]
    return v


def backtest(doc: dict, measure: str, target: float, model: str = "d/D") -> dict:
    (b,) = [
        t
        for t in doc["scale fits"]["backtests"]
        if t["measure"] == measure and t["model"] == model and t["target [mm]"] == target
    ]
    return b


def hand_wls(x, y, se):
    """(beta, covariance, chi^2) of y = a + b x, weights 1 / se^2, by the normal equations."""
    x, y, w = np.asarray(x, float), np.asarray(y, float), 1.0 / np.asarray(se, float) ** 2
    X = np.column_stack([np.ones_like(x), x])
    cov = np.linalg.inv(X.T @ (w[:, None] * X))
    beta = cov @ X.T @ (w * y)
    return beta, cov, float(np.sum(w * (y - X @ beta) ** 2))


def d_over_D(scales_mm) -> np.ndarray:
    return D_LARGE / (np.asarray(scales_mm) / 1000.0)


def test_data_on_a_line_in_d_over_D_is_recovered_and_every_backtest_agrees(tmp_path: Path):
    doc = build(tmp_path, SCALES, [line(d) for d in SCALES], wet_spreads=[2 * SIGMA] * 4)
    dry = fit(doc, "S dry")
    assert dry["allowed"], dry["sentence"]
    assert dry["intercept"] == pytest.approx(A, abs=1e-9)
    assert dry["slope"] == pytest.approx(B, abs=1e-8)
    assert dry["prediction"] == pytest.approx(line(500.0), abs=1e-9)
    assert dry["ci95_low"] < line(500.0) < dry["ci95_high"]
    assert dry["dof"] == 2 and dry["p_value"] == pytest.approx(1.0)
    assert fit(doc, "S wet")["prediction"] == pytest.approx(line(500.0) + GAP, abs=1e-9)
    gap = fit(doc, "S gap")
    assert gap["intercept"] == pytest.approx(GAP, abs=1e-9)
    assert gap["slope"] == pytest.approx(0.0, abs=1e-8)
    for measure in ("S dry", "S wet", "S gap"):
        b100, b150 = backtest(doc, measure, 100.0), backtest(doc, measure, 150.0)
        assert b100["from [mm]"] == [40.0, 60.0] and b100["dof"] == 0
        assert b100["q975"] == pytest.approx(Z975, rel=1e-12)  # two points: the normal
        assert b150["from [mm]"] == [40.0, 60.0, 100.0] and b150["dof"] == 1
        assert b150["q975"] == pytest.approx(stats.t.ppf(0.975, 1), rel=1e-12)
        for b in (b100, b150):
            assert b["consistent"] and b["verdict"] == "consistent"
            assert b["z"] == pytest.approx(0.0, abs=1e-6)
    # the gap's SE: the two independent ensembles' SEs combined
    assert backtest(doc, "S gap", 150.0)["measured_se"] == pytest.approx(
        math.hypot(se_of(SIGMA), se_of(2 * SIGMA)), rel=1e-9
    )


def test_the_alternative_ln_D_model_recovers_a_line_in_ln_D(tmp_path: Path):
    a, b = 0.55, 0.08
    doc = build(tmp_path, SCALES, [a + b * math.log(d / 1000.0) for d in SCALES])
    v = fit(doc, "S dry", "ln D")
    assert v["intercept"] == pytest.approx(a, abs=1e-9)
    assert v["slope"] == pytest.approx(b, abs=1e-9)
    assert v["prediction"] == pytest.approx(a + b * math.log(0.5), abs=1e-9)


def test_a_scale_five_se_off_the_line_fails_its_backtest(tmp_path: Path):
    dry = [line(d) for d in SCALES]
    dry[2] += 5 * SE  # 100 mm
    doc = build(tmp_path, SCALES, dry)
    # 100 mm from the exact line through 40 and 60 mm
    beta, cov, _ = hand_wls(d_over_D(SCALES[:2]), dry[:2], [SE, SE])
    x0 = np.array([1.0, D_LARGE / 0.1])
    z = (dry[2] - x0 @ beta) / math.sqrt(x0 @ cov @ x0 + SE**2)
    assert abs(z) > Z975  # the premise: 5 SE off is resolved by a two-point prediction
    b = backtest(doc, "S dry", 100.0)
    assert b["z"] == pytest.approx(z, rel=1e-9)
    assert not b["consistent"] and b["verdict"] == "not consistent"
    # 150 mm from 40, 60 and the offset 100 mm: the hand verdict of the 3-point fit
    beta, cov, chi2 = hand_wls(d_over_D(SCALES[:3]), dry[:3], [SE] * 3)
    b150 = backtest(doc, "S dry", 150.0)
    assert b150["p_value"] == pytest.approx(stats.chi2.sf(chi2, 1), rel=1e-9)
    if stats.chi2.sf(chi2, 1) < 0.05:
        assert b150["verdict"].startswith("no prediction: smaller scales inconsistent")
    else:
        x0 = np.array([1.0, D_LARGE / 0.15])
        z = (dry[3] - x0 @ beta) / math.sqrt(x0 @ cov @ x0 + SE**2)
        assert b150["z"] == pytest.approx(z, rel=1e-9)
        assert b150["consistent"] == (abs(z) <= stats.t.ppf(0.975, 1))


def test_the_interval_at_500_mm_of_three_scales_is_the_hand_computed_one(tmp_path: Path):
    scales, spreads = SCALES[:3], [SIGMA, 0.5 * SIGMA, 2 * SIGMA]
    se = [se_of(s) for s in spreads]
    centres = [line(d) + o * s for d, o, s in zip(scales, [0.5, -0.5, 0.5], se)]
    doc = build(tmp_path, scales, centres, spreads=spreads)
    beta, cov, chi2 = hand_wls(d_over_D(scales), centres, se)
    assert stats.chi2.sf(chi2, 1) >= 0.05  # the premise: consistent scales
    x0 = np.array([1.0, D_LARGE / 0.5])
    half = stats.t.ppf(0.975, 1) * math.sqrt(x0 @ cov @ x0)
    v = fit(doc, "S dry")
    assert v["allowed"], v["sentence"]
    assert [v["intercept"], v["slope"]] == pytest.approx(list(beta), rel=1e-9)
    assert [v["intercept_se"], v["slope_se"]] == pytest.approx(np.sqrt(np.diag(cov)), rel=1e-9)
    assert v["chi2"] == pytest.approx(chi2, rel=1e-6)
    assert v["prediction"] == pytest.approx(x0 @ beta, rel=1e-9)
    assert v["ci95_high"] - v["prediction"] == pytest.approx(half, rel=1e-9)
    assert v["prediction"] - v["ci95_low"] == pytest.approx(half, rel=1e-9)


def test_two_ensemble_scales_are_refused_and_a_one_run_scale_is_only_a_target(tmp_path: Path):
    scales = [40.0, 60.0, 100.0]
    config = write_config(tmp_path / "studies.toml", scales)
    text = config.read_text().replace("seeds = 4\n", "seeds = 1\n", 3)
    config.write_text(text.replace("seeds = 1\n", "seeds = 4\n", 2))  # s100: one seed
    results = tmp_path / "results"
    for d in scales[:2]:
        m = line(d) + SIGMA * SPREAD
        write_findings(results, f"s{d:g}", {"dry": m, "wet": m + GAP})
    run = line(100.0) + 0.03
    write_findings(results, "s100", {"dry": np.array([run]), "wet": np.array([run + GAP])})
    doc = trend.build([f"s{d:g}" for d in scales], config, results)
    for v in doc["scale fits"]["fits"]:
        assert not v["allowed"]
        assert v["sentence"].startswith("no prediction at 500 mm: fewer than 3 ensemble scales")
    assert fit(doc, "S dry")["reason"] == "fewer than 3 ensemble scales (2: 40, 60 mm)"
    assert fit(doc, "S dry")["left out"] == [
        "s100 (100 mm: one run per case, its SE without the spread between insertion seeds)"
    ]
    b = backtest(doc, "S dry", 100.0)
    beta, cov, _ = hand_wls(d_over_D(scales[:2]), [line(40.0), line(60.0)], [SE, SE])
    x0 = np.array([1.0, D_LARGE / 0.1])
    assert b["one_run"] and b["measured_se"] == pytest.approx(SE, rel=1e-12)  # its own SE
    assert b["predicted"] == pytest.approx(line(100.0), abs=1e-9)
    assert b["z"] == pytest.approx(0.03 / math.sqrt(x0 @ cov @ x0 + SE**2), rel=1e-6)
    assert b["verdict"] == "not consistent (target one run: its SE without the seed spread)"


def test_scattered_scales_with_tiny_errors_are_refused_as_inconsistent(tmp_path: Path):
    centres = [0.30, 0.36, 0.28, 0.34]
    doc = build(tmp_path, SCALES, centres, spreads=[1e-4] * 4)
    _, _, chi2 = hand_wls(d_over_D(SCALES), centres, [se_of(1e-4)] * 4)
    p = stats.chi2.sf(chi2, 2)
    assert p < 0.05
    v = fit(doc, "S dry")
    assert not v["allowed"] and "prediction" not in v
    assert v["p_value"] == pytest.approx(p, rel=1e-6, abs=1e-300)
    assert v["sentence"].startswith("no prediction at 500 mm: scales inconsistent: chi²/dof = ")


def test_a_flat_series_predicts_its_level_with_an_unresolved_slope(tmp_path: Path):
    centres = [0.3 + o * SE for o in (0.5, -0.5, -0.5, 0.5)]
    doc = build(tmp_path, SCALES, centres)
    beta, cov, _ = hand_wls(d_over_D(SCALES), centres, [SE] * 4)
    assert abs(beta[1]) <= stats.t.ppf(0.975, 2) * math.sqrt(cov[1, 1])  # the premise
    v = fit(doc, "S dry")
    assert v["allowed"] and not v["slope_resolved"]
    assert "slope not resolved" in v["sentence"]
    assert v["ci95_low"] < 0.3 < v["ci95_high"]


def test_time_to_steady_state_and_core_contrast_are_fitted_by_the_same_rule(tmp_path: Path):
    core = [(0.6 - 2.0 * D_LARGE / (d / 1000.0), 0.3) for d in SCALES]  # dry on a line, wet flat
    doc = build(tmp_path, SCALES, [line(d) for d in SCALES], core=core)
    starts = 0.5 + 0.1 * np.arange(4)  # test_ensemble_trend's member windows, every scale
    t = fit(doc, "t_ss dry")
    assert t["intercept"] == pytest.approx(starts.mean(), abs=1e-9)
    assert t["slope"] == pytest.approx(0.0, abs=1e-8)
    assert fit(doc, "core dry")["intercept"] == pytest.approx(0.6, abs=1e-9)
    assert fit(doc, "core dry")["slope"] == pytest.approx(-2.0, abs=1e-8)
    gap = fit(doc, "core gap")  # wet - dry
    assert gap["prediction"] == pytest.approx(0.3 - (0.6 - 2.0 * D_LARGE / 0.5), abs=1e-9)
    assert backtest(doc, "core gap", 100.0)["measured_se"] == pytest.approx(
        math.sqrt(2) * se_of(SIGMA), rel=1e-9
    )


def test_outputs_hold_the_backtests_and_the_figure_the_fits(tmp_path: Path):
    config = write_config(tmp_path / "studies.toml", SCALES)
    for d in SCALES:
        m = line(d) + SIGMA * SPREAD
        write_findings(tmp_path / "r", f"s{d:g}", {"dry": m, "wet": m + GAP})
    fig, out = tmp_path / "trend.png", tmp_path / "o"
    doc = trend.run([f"s{d:g}" for d in SCALES], config, tmp_path / "r", out, fig)
    assert fit(doc, "S dry")["allowed"] and fig.stat().st_size > 10_000
    with open(out / "trend_backtest.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    dry = [r for r in rows if r["measure"] == "S dry" and r["model"] == "d/D"]
    assert [(r["target [mm]"], r["from [mm]"]) for r in dry] == [
        ("100", "40+60"),
        ("150", "40+60+100"),
    ]
    assert all(r["verdict"] == "consistent" for r in dry)
    saved = json.loads((out / "trend.json").read_text())
    assert saved["scale fits"]["model"] == "d/D"
    assert len(saved["scale fits"]["backtests"]) == len(rows)
    md = trend.markdown(saved)
    assert "| steady S, dry | d/D | 100 (s100) | 40 + 60 |" in md
