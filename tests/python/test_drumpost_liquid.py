"""drumpost.liquid (where the liquid sits) against volumes worked out by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from drumpost.errors import MissingColumnError, OptionError
from drumpost.geometry import DrumGeometry
from drumpost.liquid import BRIDGES, FILM, cell_rows, ensemble_rows, liquid_frame, series_rows
from drumpost.particles import ParticleFrame
from drumpost.species import SpeciesSpec

GEO = DrumGeometry(axis="y", centre=(0.0, 0.0), radius=0.03)
C0 = 0.03


def frame(pos, radius, film, bridges) -> ParticleFrame:
    pos = np.asarray(pos, dtype=float)
    return ParticleFrame(
        step=7,
        pos=pos,
        radius=np.asarray(radius, dtype=float),
        extra={FILM: np.asarray(film, dtype=float), BRIDGES: np.asarray(bridges, dtype=float)},
        columns=["x", "y", "z", "radius", FILM, BRIDGES],
    )


def volume(r):
    return 4.0 / 3.0 * math.pi * np.asarray(r, dtype=float) ** 3


def cell(rows, species, ring):
    return next(r for r in rows if r["species"] == species and r["ring"] == ring)


def random_bed(rng, n=400):
    """Particles of 1 and 2 mm radius on a disc of radius 0.9 R, at random axial positions."""
    rr = 0.027 * np.sqrt(rng.random(n))
    phi = rng.random(n) * 2 * math.pi
    pos = np.column_stack([rr * np.cos(phi), rng.uniform(-0.007, 0.007, n), rr * np.sin(phi)])
    radius = np.where(rng.random(n) < 0.2, 0.002, 0.001)
    return pos, radius


def test_static_film_gives_the_starting_content_in_every_cell():
    # every particle's film is c0 V_p and no bridge holds liquid: each cell's liquid over its
    # volume is c0, and a cell's share is its volume over the bed's
    rng = np.random.default_rng(3)
    pos, radius = random_bed(rng)
    lf = liquid_frame(
        frame(pos, radius, C0 * volume(radius), np.zeros(len(radius))), SpeciesSpec(), GEO, rings=5
    )
    rows = cell_rows(lf)
    vol = volume(radius)
    for r in rows:
        if r["particles"]:
            assert r["film_content"] == pytest.approx(C0, rel=1e-14)
            assert r["held_content"] == pytest.approx(C0, rel=1e-14)
    large = radius > 0.0015
    assert cell(rows, "large", "all")["share"] == pytest.approx(
        vol[large].sum() / vol.sum(), rel=1e-14
    )


def test_moved_liquid_keeps_the_bed_content_and_shows_where_it_went():
    # half of every small particle's film moved to the large ones (in proportion to their
    # volume) and a quarter of what remains on the small ones sits in bridges: the bed still
    # holds c0 of its volume; the small ones hold c0 / 2 (film 3/8 c0), the large ones
    # c0 (1 + V_s / (2 V_l)) with V_s, V_l the species' volumes
    rng = np.random.default_rng(4)
    pos, radius = random_bed(rng)
    vol = volume(radius)
    large = radius > 0.0015
    vs, vl = vol[~large].sum(), vol[large].sum()
    held = np.where(large, C0 * vol * (1 + 0.5 * vs / vl), 0.5 * C0 * vol)
    bridges = np.where(large, 0.0, 0.25 * held)
    rows = cell_rows(
        liquid_frame(frame(pos, radius, held - bridges, bridges), SpeciesSpec(), GEO, 5)
    )
    assert cell(rows, "both", "all")["held_content"] == pytest.approx(C0, rel=1e-13)
    assert cell(rows, "small", "all")["held_content"] == pytest.approx(C0 / 2, rel=1e-13)
    assert cell(rows, "small", "all")["film_content"] == pytest.approx(3 * C0 / 8, rel=1e-13)
    assert cell(rows, "large", "all")["held_content"] == pytest.approx(
        C0 * (1 + 0.5 * vs / vl), rel=1e-13
    )
    shares = [cell(rows, s, "all")["share"] for s in ("small", "large")]
    assert shares[0] == pytest.approx(0.5 * vs / (vs + vl), rel=1e-13)
    assert sum(shares) == pytest.approx(1.0, rel=1e-14)


def test_rings_count_the_particles_by_distance_from_the_axis():
    # four particles at r = 0.1, 0.3, 0.5, 0.95 R (at different axial positions): one in each of
    # the rings 0, 1, 2, 4 of five; ring 3 is empty (no content)
    R = GEO.radius
    rr = np.array([0.1, 0.3, 0.5, 0.95]) * R
    pos = np.column_stack(
        [
            rr * np.cos([0.0, 1.0, 2.0, 4.0]),
            [0.0, 0.004, -0.004, 0.0],
            rr * np.sin([0.0, 1.0, 2.0, 4.0]),
        ]
    )
    radius = np.array([0.001, 0.001, 0.002, 0.002])
    rows = cell_rows(
        liquid_frame(frame(pos, radius, C0 * volume(radius), np.zeros(4)), SpeciesSpec(), GEO, 5)
    )
    assert [cell(rows, "both", str(k))["particles"] for k in range(5)] == [1, 1, 1, 0, 1]
    assert math.isnan(cell(rows, "both", "3")["held_content"])
    assert cell(rows, "small", "1")["particles"] == 1 and cell(rows, "large", "1")["particles"] == 0


def test_ensemble_interval_is_the_student_t_interval_of_the_member_means():
    rng = np.random.default_rng(5)
    pos, radius = random_bed(rng)
    vol = volume(radius)
    members, factors = [], [0.8, 1.0, 1.3]
    for f in factors:  # every particle holds f c0 of its volume
        members.append(
            cell_rows(
                liquid_frame(
                    frame(pos, radius, f * C0 * vol, np.zeros(len(vol))), SpeciesSpec(), GEO, 5
                )
            )
        )
    row = cell(ensemble_rows(members), "small", "all")
    values = C0 * np.array(factors)
    half = stats.t.ppf(0.975, 2) * values.std(ddof=1) / math.sqrt(3)
    assert row["members"] == 3
    assert row["held_content"] == pytest.approx(values.mean(), rel=1e-13)
    assert row["held_content_low"] == pytest.approx(values.mean() - half, rel=1e-12)
    assert row["held_content_high"] == pytest.approx(values.mean() + half, rel=1e-12)


def test_a_dump_without_films_and_bad_input_are_refused():
    pos = np.zeros((2, 3))
    no_films = ParticleFrame(
        step=0, pos=pos, radius=np.full(2, 0.001), columns=["x", "y", "z", "radius"]
    )
    with pytest.raises(
        MissingColumnError, match="f_liquidFilm.*liquid_migration 1 -var dump_liquid 1"
    ):
        liquid_frame(no_films, SpeciesSpec(), GEO, 5)
    negative = frame(pos, [0.001, 0.002], [-1e-12, 1e-12], [0.0, 0.0])
    with pytest.raises(OptionError, match="negative f_liquidFilm"):
        liquid_frame(negative, SpeciesSpec(), GEO, 5)
    with pytest.raises(OptionError, match="--rings must be >= 1"):
        liquid_frame(frame(pos, [0.001, 0.002], [0.0, 0.0], [0.0, 0.0]), SpeciesSpec(), GEO, 0)


def test_the_series_follows_the_whole_bed_at_the_steps_every_member_has():
    # member A at steps 0 and 10, member B at 0, 10 and 20: the series has steps 0 and 10, one row
    # per species, each the mean of the members' whole-bed content at that step
    rng = np.random.default_rng(6)
    pos, radius = random_bed(rng)
    vol = volume(radius)

    def rows(f):
        return cell_rows(
            liquid_frame(frame(pos, radius, f * C0 * vol, 0 * vol), SpeciesSpec(), GEO, 5)
        )

    a = {0: rows(1.0), 10: rows(0.8)}
    b = {0: rows(1.0), 10: rows(0.6), 20: rows(0.5)}
    out = series_rows([a, b], {0: 0.0, 10: 0.5, 20: 1.0})
    assert [(r["step"], r["species"]) for r in out] == [
        (0, "small"),
        (0, "large"),
        (0, "both"),
        (10, "small"),
        (10, "large"),
        (10, "both"),
    ]
    assert out[3]["revolutions"] == 0.5
    assert out[3]["held_content"] == pytest.approx(0.7 * C0, rel=1e-13)
    assert out[3]["members"] == 2
