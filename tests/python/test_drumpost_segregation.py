"""Segregation index (Gao et al. 2011, Eq. 5-7) against answers derived by hand."""

from __future__ import annotations

import numpy as np
import pytest
from drumpost_testdata import bed_points, separated_bed

from drumpost.errors import OptionError
from drumpost.geometry import DrumGeometry
from drumpost.particles import ParticleFrame
from drumpost.segregation import cell_stats, segregation_index, segregation_of_frame
from drumpost.species import SpeciesSpec


def frame(pos, radius, types) -> ParticleFrame:
    return ParticleFrame(
        step=0, pos=pos, ids=np.arange(1, len(pos) + 1), types=types, radius=radius
    )


def test_fully_separated_equal_volumes_gives_exactly_one_half():
    # The paper's initial state, 1:1 volume ratio (N_small = 8 N_large for d = 2, 4 mm). Every
    # occupied cell holds one species only (the interface x = 0 is a cell boundary), so
    # a_i in {0, 1}, a_bar = 1/2 and (a_i - a_bar)^2 = 1/4 in every cell with k_i > 0:
    # S = sqrt(sum k_i / 4 / sum k_i) = 1/2 whatever the weights.
    rng = np.random.default_rng(1)
    pos, radius, types = separated_bed(1200, 9600, rng)
    S = segregation_of_frame(frame(pos, radius, types)).index()
    assert pytest.approx(0.5, abs=1e-12) == S


def test_fully_separated_unequal_volumes_gives_sqrt_abar_one_minus_abar():
    # Same argument with a_bar = V_L / V_tot = 1000*8 / (1000*8 + 4000) = 2/3:
    # (a_i - a_bar)^2 is (1/3)^2 in large cells and (2/3)^2 in small cells; the weights of the
    # large cells sum to a_bar, so S^2 = a_bar (1-a_bar)^2 + (1-a_bar) a_bar^2 = a_bar (1-a_bar).
    rng = np.random.default_rng(2)
    pos, radius, types = separated_bed(1000, 4000, rng)
    S = segregation_of_frame(frame(pos, radius, types)).index()
    assert pytest.approx(np.sqrt(2 / 9), abs=1e-12) == S


def test_hand_computed_three_cells():
    # cell A [0,20) x [-20,0) mm: one 4 mm (counts 8) + eight 2 mm -> N = 16, a = 1/2
    # cell B [20,40) mm: two 4 mm -> N = 16, a = 1;  cell C [-20,0) mm: sixteen 2 mm -> a = 0
    # a_bar = (8 + 16) / 48 = 1/2, k_i = 1/3 each, S^2 = (0 + 1/4 + 1/4)/3 = 1/6.
    pts, rad = [], []
    pts += [(0.010, 0, -0.010)]
    rad += [0.002]
    pts += [(0.002 + 0.002 * i, 0, -0.005) for i in range(8)]
    rad += [0.001] * 8
    pts += [(0.025, 0, -0.010), (0.035, 0, -0.010)]
    rad += [0.002] * 2
    pts += [(-0.001 - 0.001 * i, 0, -0.015) for i in range(16)]
    rad += [0.001] * 16
    pos, radius = np.array(pts), np.array(rad)
    types = np.where(radius > 0.0015, 1, 2)
    cs = segregation_of_frame(frame(pos, radius, types))
    assert sorted(cs.n_equiv.tolist()) == [16.0, 16.0, 16.0]
    assert sorted(cs.a.tolist()) == [0.0, 0.5, 1.0]
    assert cs.index() == pytest.approx(np.sqrt(1 / 6), abs=1e-14)


def test_uniform_random_mix_matches_binomial_expectation():
    # Equal-size particles at fixed positions, each independently of the tracked species with
    # probability p. With n_i particles in cell i (M occupied cells, N particles),
    # a_i = X_i / n_i, X_i ~ Binomial(n_i, p); with k_i = n_i / N:
    #   sum k_i (a_i - a_bar)^2 = sum k_i (a_i - p)^2 - (a_bar - p)^2
    #   E[...] = sum (n_i/N) p(1-p)/n_i - p(1-p)/N = p (1-p) (M - 1) / N.
    rng = np.random.default_rng(3)
    N, p = 3000, 0.3
    pos = bed_points(N, rng)
    xz = DrumGeometry().project(pos)
    M = cell_stats(xz, np.ones(N), np.zeros(N, bool)).n_equiv.size
    expect = p * (1 - p) * (M - 1) / N
    s2 = []
    for _ in range(400):
        tr = rng.random(N) < p
        s2.append(segregation_index(xz, np.ones(N), tr) ** 2)
    s2 = np.array(s2)
    se = s2.std(ddof=1) / np.sqrt(s2.size)
    assert abs(s2.mean() - expect) < 4 * se
    # and the expectation is far from 0 and from the separated value: the test can fail
    assert 0.01 < expect < 0.1


def test_species_swap_invariance():
    # a_i -> 1 - a_i and a_bar -> 1 - a_bar leave (a_i - a_bar)^2 unchanged
    rng = np.random.default_rng(4)
    n = 4000
    pos = bed_points(n, rng)
    large = rng.random(n) < np.clip(0.5 + 3 * pos[:, 0], 0, 1)  # partly segregated
    radius = np.where(large, 0.002, 0.001)
    types = np.where(large, 1, 2)
    fr = frame(pos, radius, types)
    s_large = segregation_of_frame(fr, SpeciesSpec(tracked="large")).index()
    s_small = segregation_of_frame(fr, SpeciesSpec(tracked="small")).index()
    s_t1 = segregation_of_frame(fr, SpeciesSpec(by="type", types=frozenset({1}))).index()
    s_t2 = segregation_of_frame(fr, SpeciesSpec(by="type", types=frozenset({2}))).index()
    fr_swapped = frame(pos, radius, 3 - types)
    s_sw = segregation_of_frame(fr_swapped, SpeciesSpec(by="type", types=frozenset({1}))).index()
    assert 0.05 < s_large < 0.5
    for s in (s_small, s_t1, s_t2, s_sw):
        assert s == pytest.approx(s_large, rel=1e-12)


def test_one_cell_through_the_thickness_and_empty_cells():
    # moving particles along the axis (y) must not change S; empty cells weigh nothing, so
    # S does not depend on how much empty drum the grid covers (shift by whole cells)
    rng = np.random.default_rng(5)
    n = 2000
    pos = bed_points(n, rng)
    large = rng.random(n) < 0.4
    radius = np.where(large, 0.002, 0.001)
    fr = frame(pos, radius, np.where(large, 1, 2))
    s0 = segregation_of_frame(fr).index()
    pos2 = pos.copy()
    pos2[:, 1] = rng.uniform(-0.007, 0.007, n)
    assert segregation_of_frame(frame(pos2, radius, fr.types)).index() == pytest.approx(s0)
    assert segregation_of_frame(fr, origin=(-0.2, 0.1)).index() == pytest.approx(s0)
    # a different grid phase generally changes S (the test of the origin option can fail)
    assert segregation_of_frame(fr, origin=(0.01, 0.01)).index() != pytest.approx(s0, rel=1e-9)


def test_cell_size_limit_single_cell_gives_zero():
    # one cell holding everything: a_1 = a_bar, so S = 0
    rng = np.random.default_rng(6)
    pos = bed_points(500, rng)
    large = rng.random(500) < 0.5
    fr = frame(pos, np.where(large, 0.002, 0.001), np.where(large, 1, 2))
    assert segregation_of_frame(fr, cell=2.0, origin=(-1.0, -1.0)).index() == 0.0


def test_bad_options_are_named():
    pos = np.zeros((3, 3))
    with pytest.raises(OptionError, match="cell size"):
        segregation_index(pos[:, :2], np.ones(3), np.ones(3, bool), cell=0.0)
    with pytest.raises(OptionError, match="two particle sizes"):
        SpeciesSpec().is_large(frame(pos, np.full(3, 0.001), np.ones(3, int)))
    with pytest.raises(OptionError, match="'radius' or 'type'"):
        SpeciesSpec(by="colour")


def test_random_mix_reference_matches_the_binomial_expectation():
    # equal sizes, species permuted with the count fixed (hypergeometric cells, a_bar = p
    # exactly): E[(a_i - p)^2] = p(1-p)/n_i (N-n_i)/(N-1), so
    # E[S^2] = sum (n_i/N) p(1-p)/n_i (N-n_i)/(N-1) = p(1-p)(M-1)/(N-1)
    from drumpost.segregation import random_mix_reference

    rng = np.random.default_rng(7)
    N = 3000
    pos = bed_points(N, rng)
    types = np.where(np.arange(N) < 900, 1, 2)  # p = 0.3, arranged in id order, not mixed
    fr = frame(pos, np.full(N, 0.001), types)
    sp = SpeciesSpec(by="type", types=frozenset({1}))
    M = segregation_of_frame(fr, sp).n_equiv.size
    mean, std = random_mix_reference(fr, sp, samples=200, seed=1)
    expect = np.sqrt(0.3 * 0.7 * (M - 1) / (N - 1))
    # E[S] <= sqrt(E[S^2]) (Jensen); the gap is of order var/(8 E^3), far below 2 %
    assert mean == pytest.approx(expect, rel=0.02)
    assert std > 0


def test_auto_cell_keeps_the_paper_ratio_but_two_large_diameters():
    from drumpost.segregation import auto_cell

    two_sizes = frame(np.zeros((2, 3)), np.array([0.001, 0.002]), np.array([2, 1]))
    assert auto_cell(DrumGeometry(radius=0.25), two_sizes) == pytest.approx(0.02)  # 500/25 mm
    assert auto_cell(DrumGeometry(radius=0.024), two_sizes) == pytest.approx(0.008)  # 2 x 4 mm
    assert auto_cell(DrumGeometry(radius=0.024)) == pytest.approx(0.048 / 25)  # no sizes known
