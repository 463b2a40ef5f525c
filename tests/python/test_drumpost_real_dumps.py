"""drumpost on real LIGGGHTS output (tests/python/data/drumpost_wet_test, see its README),
checked against what LIGGGHTS states independently in the same files."""

from __future__ import annotations

import gzip
import re
from pathlib import Path

import numpy as np
import pytest

from drumpost.forces import build_networks
from drumpost.geometry import DrumGeometry
from drumpost.pairs import history_names_for, iter_pair_frames
from drumpost.particles import iter_particle_frames
from drumpost.runinfo import TimeAxis, parse_log
from drumpost.segregation import segregation_of_frame

DATA = Path(__file__).parent / "data" / "drumpost_wet_test"


def plain_rows(name: str):
    """The particle table by plain string splitting (independent of drumpost's reader)."""
    with gzip.open(DATA / name, "rt") as fh:
        lines = fh.read().splitlines()
    head = lines[8].split()[2:]
    return head, [list(map(float, ln.split())) for ln in lines[9:]]


def printed(pattern: str) -> str:
    """A value from a line the case printed ('drum: ...'), not from the echoed command."""
    with gzip.open(DATA / "log.liggghts.gz", "rt") as fh:
        text = fh.read()
    return re.search(r"^drum: .*" + pattern, text, re.M).group(1)


def test_separated_fill_gives_the_analytic_S0():
    head, rows = plain_rows("particles_0.dump.gz")
    r = np.array([row[head.index("radius")] for row in rows])
    x = np.array([row[head.index("x")] for row in rows])
    large = r > 0.0015
    # the case prints its counts; the fill put all large right and all small left of x = 0
    assert (int((~large).sum()), int(large.sum())) == (
        int(printed(r"N_small = (\d+)")),
        int(printed(r"N_large = (\d+)")),
    )
    assert np.all(x[large] > 0) and np.all(x[~large] < 0)
    # fully separated: S = sqrt(a (1 - a)) with a = 8 N_L / (8 N_L + N_S) (docs, derivation)
    a = 8 * large.sum() / (8 * large.sum() + (~large).sum())
    fr = next(iter_particle_frames([DATA / "particles_0.dump.gz"]))
    geo = DrumGeometry(radius=float(printed(r"D = (\S+) m")) / 2)
    for cell in (0.02, 0.004):
        S = segregation_of_frame(fr, geometry=geo, cell=cell).index()
        assert pytest.approx(np.sqrt(a * (1 - a)), abs=1e-12) == S


def test_pair_dump_matches_particle_dump_and_contact_counts():
    log = parse_log(DATA / "log.liggghts.gz")
    assert log.pair_computes["pgl"] == [
        "pos",
        "id",
        "force",
        "force_normal",
        "force_tangential",
        "delta",
    ]
    pf = next(
        iter_pair_frames(
            [DATA / "pairs_8445.dump.gz"],
            None,
            log.pair_computes,
            history_names_for(log.pair_models),
        )
    )
    fr = next(iter_particle_frames([DATA / "particles_8445.dump.gz"]))
    assert pf.step == fr.step == 8445
    # centres in the pair dump are the particles' centres (ids and pos columns mapped right)
    idx = {int(i): k for k, i in enumerate(fr.ids)}
    k1 = np.array([idx[int(i)] for i in pf.values["id1"]])
    k2 = np.array([idx[int(i)] for i in pf.values["id2"]])
    np.testing.assert_allclose(pf.vec("x1", "y1", "z1"), fr.pos[k1], atol=2e-8)
    np.testing.assert_allclose(pf.vec("x2", "y2", "z2"), fr.pos[k2], atol=2e-8)
    # delta is r1 + r2 - distance (6 printed digits)
    dist = np.linalg.norm(fr.pos[k2] - fr.pos[k1], axis=1)
    np.testing.assert_allclose(pf.values["delta"], fr.radius[k1] + fr.radius[k2] - dist, atol=1e-7)
    # touching pairs = sum of compute contact/atom over the particles / 2
    net = build_networks(pf, fr)
    head, rows = plain_rows("particles_8445.dump.gz")
    ncont = sum(row[head.index("c_ncont")] for row in rows)
    assert net.contacts.n == ncont / 2
    # bridges of separated pairs cannot exceed all bridges the model counts (pair + wall)
    nb = sum(row[head.index("f_liquidBridgeCount")] for row in rows)
    assert 0 < net.bridges.n <= nb / 2


def test_time_and_revolutions_from_the_log():
    log = parse_log(DATA / "log.liggghts.gz")
    dt = float(printed(r"dt = (\S+) s, small"))
    period = float(printed(r"period T = (\S+) s"))
    assert log.timestep == pytest.approx(dt, rel=1e-12)
    assert log.rpm == pytest.approx(60 / period, rel=1e-12)
    assert log.drum_diameter == pytest.approx(0.04)
    ta = TimeAxis.build(None, None, 0, log)
    t = ta.time(8445)
    assert t == pytest.approx(8445 * dt, rel=1e-6)
    assert ta.revolutions(8445, t) == pytest.approx(8445 * dt / period, rel=1e-6)
