"""Ensemble aggregation of S(t) and plateau windows on constructed members."""

from __future__ import annotations

import numpy as np
import pytest

from drumpost.ensemble import ScheduleMismatchError, aggregate_series, common_schedule
from drumpost.errors import DrumpostError
from drumpost.plateau import ensemble_plateau, plateau_estimate
from drumpost.significance import NOT_RESOLVED, RESOLVED_LESS, compare

STEPS = np.arange(0, 30001, 1000)


def curve(x, plateau, knee=1.0):
    """Linear fall from 0.5 to the plateau at x = knee, flat after."""
    return np.where(x < knee, 0.5 + (plateau - 0.5) * x / knee, plateau)


def test_members_offsets_give_their_mean_and_standard_error_at_every_step():
    x = STEPS / 10000.0
    offsets = np.array([-0.01, 0.0, 0.004, 0.012])
    vals = [curve(x, 0.25) + o for o in offsets]
    agg = aggregate_series(["a", "b", "c", "d"], [STEPS] * 4, vals, x=[x] * 4)
    s = np.sqrt(np.sum((offsets - offsets.mean()) ** 2) / 3)
    assert np.allclose(agg.mean, curve(x, 0.25) + offsets.mean())
    assert np.allclose(agg.spread, s) and np.allclose(agg.se, s / 2)
    lo, hi = agg.interval(0.95)
    assert np.allclose(hi - agg.mean, 3.182446305284263 * s / 2)  # t(0.975, 3 dof)
    assert np.array_equal(agg.steps, STEPS) and np.all(agg.n == 4)


def test_frames_without_s_are_counted_per_step():
    v1 = np.r_[np.nan, 0.3, 0.2]
    v2 = np.r_[np.nan, 0.5, 0.4]
    agg = aggregate_series(["a", "b"], [[0, 10, 20]] * 2, [v1, v2])
    assert list(agg.n) == [0, 2, 2]
    assert np.isnan(agg.mean[0]) and agg.mean[1] == pytest.approx(0.4)


def test_member_with_a_different_output_interval_is_refused_by_name():
    with pytest.raises(ScheduleMismatchError, match=r"dry_s3 \(16 frames.*every 2000"):
        common_schedule(["dry_s1", "dry_s2", "dry_s3"], [STEPS, STEPS, np.arange(0, 30001, 2000)])


def test_member_that_stopped_early_is_refused_by_name():
    with pytest.raises(ScheduleMismatchError, match=r"wet_s2 .*ends after step 20000"):
        aggregate_series(["wet_s1", "wet_s2"], [STEPS, STEPS[:21]], [np.zeros(31), np.zeros(21)])


def test_members_with_the_same_steps_but_another_time_axis_are_refused():
    x = STEPS / 10000.0
    with pytest.raises(ScheduleMismatchError, match="time axis.*b differ from a"):
        aggregate_series(["a", "b"], [STEPS] * 2, [x, x], x=[x, 2 * x])


def test_value_count_must_match_the_schedule():
    with pytest.raises(DrumpostError, match="member b: 30 values for 31 steps"):
        aggregate_series(["a", "b"], [STEPS] * 2, [np.zeros(31), np.zeros(30)])


def test_plateau_window_is_the_steady_stage_and_is_reported():
    x = np.linspace(0, 3, 91)  # 3 revolutions every 1/30
    rng = np.random.default_rng(1)
    S = curve(x, 0.25) + 0.002 * rng.standard_normal(x.size)
    p = plateau_estimate(x, S)
    # the smoothed fall enters the band (0.01) within one smoothing half-window of the knee
    assert 0.9 <= p.window.start <= 1.1 and p.window.end == pytest.approx(3.0)
    assert p.window.frames == int(np.sum(x >= p.window.start))
    assert p.estimate.n == p.window.frames and p.window.steady_reached
    assert abs(p.estimate.mean - 0.25) < 4 * p.estimate.se + 1e-12
    assert "frames" in p.window.text("rev")


def test_ensemble_plateaus_differing_by_many_se_are_resolved_and_equal_ones_are_not():
    x = np.linspace(0, 3, 91)
    rng = np.random.default_rng(2)

    def members(plateau, k=5):
        return np.array(
            [
                curve(x, plateau)
                + 0.003 * rng.standard_normal()
                + 0.02 * rng.standard_normal(x.size)
                for _ in range(k)
            ]
        )

    names = [f"s{j}" for j in range(5)]
    wet, dry, dry2 = (ensemble_plateau(names, x, members(p)) for p in (0.213, 0.258, 0.258))
    assert wet.estimate.kind == "ensemble" and wet.estimate.n == 5
    assert set(wet.members) == set(names)
    assert wet.window.frames == int(np.sum(x >= wet.window.start))
    assert compare(wet.estimate, dry.estimate).verdict == RESOLVED_LESS
    c = compare(dry.estimate, dry2.estimate)
    assert c.low < 0 < c.high and c.verdict == NOT_RESOLVED


def test_short_steady_stage_is_refused_with_its_length():
    x = np.linspace(0, 1, 12)
    S = curve(x, 0.25, knee=0.9)
    with pytest.raises(DrumpostError, match="steady stage .* holds"):
        plateau_estimate(x, S)
