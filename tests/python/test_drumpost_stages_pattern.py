"""Mixing-stage rule on constructed S curves; petal/moon classifier on constructed patterns."""

from __future__ import annotations

import numpy as np
import pytest
from drumpost_testdata import bed_points

from drumpost.particles import ParticleFrame
from drumpost.pattern import classify_pattern
from drumpost.stages import detect_stages, smooth


def piecewise(x, knots):
    kx, ky = zip(*knots)
    return np.interp(x, kx, ky)


X = np.arange(0, 6.0001, 0.05)  # revolutions, 121 frames


def test_dry_like_curve_stages():
    # linear fast fall 0.5 -> 0.2 over 1 rev, slow fall to 0.15 at 2.5 rev, then flat
    S = piecewise(X, [(0, 0.5), (1, 0.2), (2.5, 0.15), (6, 0.15)])
    st = detect_stages(X, S)
    assert st.S0 == 0.5 and st.S_steady == pytest.approx(0.15)
    assert st.x_fast_end == pytest.approx(1.0, abs=0.15)
    assert st.band == pytest.approx(0.01)  # noise-free tail -> the minimum band
    # smoothed curve enters 0.15 + 0.01 where the slow fall (slope 0.05/1.5) is 0.01 above:
    # x = 2.5 - 0.01 / (0.05 / 1.5) = 2.2
    assert st.x_steady_start == pytest.approx(2.2, abs=0.1)
    assert st.steady_reached
    assert st.fall_in_competition == pytest.approx(0.05, abs=0.01)
    assert st.rise_in_competition == pytest.approx(0.0, abs=0.003)
    assert st.max_fall_rate == pytest.approx(0.3, rel=0.05)


def test_wet_like_curve_rises_after_fast_fall():
    S = piecewise(X, [(0, 0.5), (1, 0.10), (2.0, 0.13), (6, 0.13)])
    st = detect_stages(X, S)
    assert st.x_fast_end == pytest.approx(1.0, abs=0.15)
    assert st.rise_in_competition == pytest.approx(0.03, abs=0.01)
    assert st.S_steady == pytest.approx(0.13)


def test_noise_sets_the_band_and_no_plateau_is_reported():
    rng = np.random.default_rng(0)
    S = piecewise(X, [(0, 0.5), (1, 0.2), (6, 0.2)]) + rng.normal(0, 0.01, X.size)
    st = detect_stages(X, S)
    assert 0.02 < st.band < 0.045  # 3 sigma of the tail, sigma = 0.01
    assert st.steady_reached
    falling = piecewise(X, [(0, 0.5), (6, 0.1)])
    st2 = detect_stages(X, falling)
    assert not st2.steady_reached
    assert detect_stages(X[:4], falling[:4]) is None


def test_smooth_is_a_centred_average():
    y = np.array([0.0, 0.0, 3.0, 0.0, 0.0, 6.0])
    np.testing.assert_allclose(smooth(y, 3), [0, 1, 1, 1, 2, 6])


def _frame(pos, large):
    return ParticleFrame(
        step=0,
        pos=pos,
        ids=np.arange(1, len(pos) + 1),
        types=np.where(large, 1, 2),
        radius=np.where(large, 0.002, 0.001),
    )


def _about_centroid(pos):
    c = pos[:, [0, 2]].mean(axis=0)
    d = pos[:, [0, 2]] - c
    return np.hypot(d[:, 0], d[:, 1]), np.arctan2(d[:, 1], d[:, 0])


@pytest.mark.parametrize("k", [3, 5, 7])
def test_petal_pattern_is_found_with_its_number(k):
    rng = np.random.default_rng(k)
    pos = bed_points(30000, rng)
    r, th = _about_centroid(pos)
    # petals: large fraction 0.5 + 0.4 cos(k theta) about the bed centroid. With volume weights
    # (large = 8 small) the large *volume* fraction still varies with k-fold symmetry.
    large = rng.random(pos.shape[0]) < 0.5 + 0.4 * np.cos(k * th)
    res = classify_pattern(_frame(pos, large))
    assert res.kind == "petal" and res.n_petals == k


@pytest.mark.parametrize("shape", ["circle", "bed-shaped"])
def test_moon_pattern_small_core(shape):
    # a small-rich core surrounded by large particles; the core either a circle about the
    # centroid or following the bed's outline (as the radial-segregation core does)
    rng = np.random.default_rng(11)
    pos = bed_points(30000, rng)
    r, th = _about_centroid(pos)
    if shape == "circle":
        core = r < 0.5 * np.percentile(r, 90)
    else:
        nb = 36
        tb = np.minimum(((th + np.pi) / (2 * np.pi) * nb).astype(int), nb - 1)
        extent = np.array([np.percentile(r[tb == k], 98) for k in range(nb)])
        core = r < 0.45 * extent[tb]
    large = np.where(core, rng.random(pos.shape[0]) < 0.05, rng.random(pos.shape[0]) < 0.7)
    res = classify_pattern(_frame(pos, large))
    assert res.kind == "moon" and res.n_petals == 0 and res.core_contrast > 0.3


def test_random_mix_is_neither():
    rng = np.random.default_rng(12)
    pos = bed_points(30000, rng)
    large = rng.random(pos.shape[0]) < 0.3
    res = classify_pattern(_frame(pos, large))
    assert res.kind == "mixed"
    assert res.dominant_amplitude < 4 * res.noise_amplitude + 0.02


def test_paper_like_curves_pass_the_qualitative_checks_and_violations_fail():
    from drumpost.series import Series
    from drumpost.validate import qualitative_checks

    def series(label, S):
        return Series(
            label,
            [
                {"step": k, "time": 60 * x, "revolutions": x, "S": s}
                for k, (x, s) in enumerate(zip(X, S))
            ],
        )

    dry = piecewise(X, [(0, 0.5), (1, 0.2), (2.5, 0.15), (6, 0.15)])
    wet = piecewise(X, [(0, 0.5), (1, 0.08), (2.0, 0.11), (6, 0.11)])
    res = {
        (c.name, c.run): c.passed
        for c in qualitative_checks([series("dry", dry), series("wet", wet)])
    }
    for run in ("dry", "wet"):
        assert res[("S0", run)] and res[("fast fall", run)] and res[("plateau", run)]
    assert res[("wet < dry", "dry vs wet")]
    # swapped labels: the wet run is now the less mixed one -> that check fails
    res = {
        (c.name, c.run): c.passed
        for c in qualitative_checks([series("dry", wet), series("wet", dry)])
    }
    assert res[("wet < dry", "dry vs wet")] is False
    # a slow linear fall never reaches a plateau and is not a fast fall
    slow = piecewise(X, [(0, 0.5), (6, 0.2)])
    res = {c.name: c.passed for c in qualitative_checks([series("dry", slow)])}
    assert res["plateau"] is False and res["fast fall"] is False


def test_noise_in_the_last_frames_does_not_move_the_fast_stage_to_the_end():
    # the smoothing window shrinks to one frame at the ends, so a noisy last step can be steeper
    # than the real fall; rule 3 searches the steepest fall where the window is complete
    S = piecewise(X, [(0, 0.5), (1, 0.2), (6, 0.2)])
    S[-2:] = [0.24, 0.16]  # a jump of -0.08 over 0.05 rev = -1.6 / rev, 5x the fall's slope
    st = detect_stages(X, S)
    assert st.x_fast_end == pytest.approx(1.0, abs=0.15)
