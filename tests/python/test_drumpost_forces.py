"""Force networks of a hand-built configuration: expected segments and statistics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drumpost.cli import main
from drumpost.errors import MissingColumnError
from drumpost.forces import build_networks, force_histogram, network_stats
from drumpost.pairs import PairLayout, iter_pair_frames
from drumpost.particles import iter_particle_frames
from drumpost.writers import write_text_dump

# Five particles in the plane y = 0 (mm): 1, 2 large (r = 2 mm), 3, 4, 5 small (r = 1 mm).
#  1 at (0, 0), 2 at (3.9, 0): overlap 0.1 mm; force on 1 = (-2, 0, 0) N (repulsion)
#  1 and 3 at (0, 2.95): overlap 0.05 mm; force on 1 = (0.3, 0, -1.0) N (normal 1 N + tangential)
#  2 and 4 at (3.9, 3.2): gap 0.2 mm, liquid bridge; force on 2 = (0, 0, +0.01) N (attraction)
#  5 far away, no pair.
POS = np.array([[0, 0, 0], [3.9, 0, 0], [0, 0, 2.95], [3.9, 0, 3.2], [100, 0, -100]]) * 1e-3
RAD = np.array([2, 2, 1, 1, 1]) * 1e-3
PAIRS = [(1, 2, (-2.0, 0, 0)), (1, 3, (0.3, 0, -1.0)), (2, 4, (0, 0, 0.01))]


def write_inputs(tmp_path: Path, bridge_hist=None, pairs=PAIRS):
    parts = np.column_stack(
        [np.arange(1, 6), [1, 1, 2, 2, 2], RAD, POS, np.zeros((5, 3)), [0, 1, 0, 1, 0]]
    )
    pp = write_text_dump(
        tmp_path / "particles_100.dump",
        [
            {
                "step": 100,
                "data": parts,
                "columns": ["id", "type", "radius", "x", "y", "z", "vx", "vy", "vz", "c_nbridge"],
            }
        ],
    )
    rows = []
    for k, (i, j, f) in enumerate(pairs):
        xi, xj = POS[i - 1], POS[j - 1]
        n = (xj - xi) / np.linalg.norm(xj - xi)
        fn = np.dot(f, n) * n
        delta = RAD[i - 1] + RAD[j - 1] - np.linalg.norm(xj - xi)
        row = [*xi, *xj, i, j, 0, *f, *fn, *(np.array(f) - fn)]
        if bridge_hist is not None:
            row.append(bridge_hist[k])
        rows.append(row + [delta])
    ncol = len(rows[0])
    pairs = write_text_dump(
        tmp_path / "pairs_100.dump",
        [
            {
                "step": 100,
                "data": np.array(rows),
                "columns": [f"c_pgl[{k}]" for k in range(1, ncol + 1)],
            }
        ],
        label="ENTRIES",
    )
    return pp, pairs


def wet_pack_history_names(tmp_path: Path, compute_keywords: str):
    """Log of the pack's wet model set with a pair compute; returns (run info, history names)."""
    from drumpost.pairs import history_names_for
    from drumpost.runinfo import parse_log

    log = tmp_path / "log.liggghts"
    log.write_text(
        "pair_style gran model lsd tangential lsd cohesion liquid_bridge "
        f"rolling_friction lsd\ncompute pgl all pair/gran/local {compute_keywords}\n"
    )
    info = parse_log(log)
    return info, history_names_for(info.pair_models)


def test_hand_built_network_segments_and_statistics(tmp_path: Path):
    pp, pairs = write_inputs(tmp_path)
    particles = next(iter_particle_frames([pp]))
    pf = next(iter_pair_frames([pairs]))
    net = build_networks(pf, particles)
    # contacts: (1,2) with 2 N and (1,3) with the normal part 1 N; bridge: (2,4) with 0.01 N
    assert net.contacts.n == 2 and net.bridges.n == 1 and not net.bridges_complete
    np.testing.assert_allclose(net.contacts.force, [2.0, 1.0], rtol=1e-9)
    np.testing.assert_allclose(net.contacts.p1 * 1e3, [[0, 0], [0, 0]], atol=1e-9)
    np.testing.assert_allclose(net.contacts.p2 * 1e3, [[3.9, 0], [0, 2.95]], atol=1e-9)
    np.testing.assert_allclose(net.bridges.p1 * 1e3, [[3.9, 0]], atol=1e-9)
    np.testing.assert_allclose(net.bridges.p2 * 1e3, [[3.9, 3.2]], atol=1e-9)
    np.testing.assert_allclose(net.bridges.force, [0.01], rtol=1e-9)
    st = network_stats(net, particles)
    assert st["coordination_number"] == pytest.approx(2 * 2 / 5)
    assert st["bridges_per_particle"] == pytest.approx(2 * 1 / 5)
    assert st["share_LL"] == pytest.approx(0.5) and st["share_LS"] == pytest.approx(0.5)
    assert st["share_SS"] == 0.0
    assert st["mean_contact_force"] == pytest.approx(1.5)
    assert st["mean_bridge_count"] == pytest.approx(2 / 5)
    # f/<f> = 4/3 and 2/3: density 1/(2*0.125) in the bins holding them
    edges, dens, mean = force_histogram(net.contacts.force, bins=40, fmax=5.0)
    assert mean == pytest.approx(1.5)
    hit = np.nonzero(dens)[0]
    assert list(hit) == [int((2 / 3) / 0.125), int((4 / 3) / 0.125)]
    np.testing.assert_allclose(dens[hit], 0.5 / 0.125)
    # total measure: |F| of the (1,3) contact = sqrt(0.3^2 + 1)
    tot = build_networks(pf, particles, measure="total")
    np.testing.assert_allclose(tot.contacts.force, [2.0, np.sqrt(1.09)], rtol=1e-9)


def test_bridge_force_column_separates_touching_bridges(tmp_path: Path):
    # history value = bridge force (attractive positive). Pair (1,3) now touches with a 0.2 N
    # bridge: force on 1 along n = +z is -1.0 (contact) + 0.2 (bridge) = -0.8 N -> give that.
    wet_pairs = [(1, 2, (-2.0, 0, 0)), (1, 3, (0.0, 0, -0.8)), (2, 4, (0, 0, 0.01))]
    pp, pairs = write_inputs(tmp_path, bridge_hist=[0.0, 0.2, 0.01], pairs=wet_pairs)
    lay = PairLayout.parse("pos id force force_normal force_tangential history delta", "F_bridge")
    particles = next(iter_particle_frames([pp]))
    pf = next(iter_pair_frames([pairs], lay))
    net = build_networks(pf, particles, bridge_column="F_bridge")
    np.testing.assert_allclose(net.contacts.force, [2.0, 1.0], rtol=1e-9)  # bridge removed
    assert net.bridges.n == 2 and net.bridges_complete
    np.testing.assert_allclose(sorted(net.bridges.force), [0.01, 0.2])


def test_positions_from_particle_dump_when_pairs_lack_pos(tmp_path: Path):
    pp, _ = write_inputs(tmp_path)
    rows = [[2, 1, 2.0, 0, 0, 0.1e-3]]  # id1 id2 fx fy fz delta: the (1,2) contact seen from 2
    p = write_text_dump(
        tmp_path / "pairs_x.dump",
        [
            {
                "step": 100,
                "data": np.array(rows),
                "columns": ["id1", "id2", "fx", "fy", "fz", "delta"],
            }
        ],
        label="ENTRIES",
    )
    particles = next(iter_particle_frames([pp]))
    net = build_networks(next(iter_pair_frames([p])), particles)
    np.testing.assert_allclose(net.contacts.p1 * 1e3, [[3.9, 0]], atol=1e-9)
    # force on bed particle 2 is +2 N along x; n = (x1 - x2)/|x1 - x2| = (-1, 0, 0), F.n = -2
    # (repulsive), so the contact force is 2 N
    np.testing.assert_allclose(net.contacts.force, [2.0])
    with pytest.raises(MissingColumnError, match="need particle centres"):
        build_networks(next(iter_pair_frames([p])), None)


def test_forces_command_writes_stats(tmp_path: Path):
    pp, pairs = write_inputs(tmp_path)
    out = tmp_path / "stats.csv"
    rc = main(
        [
            "forces",
            str(pairs),
            "--particles",
            str(pp),
            "--stats",
            str(out),
            "--contacts-plot",
            str(tmp_path / "c.png"),
            "--bridges-plot",
            str(tmp_path / "b.png"),
            "--histogram",
            str(tmp_path / "h.png"),
            "--no-progress",
        ]
    )
    assert rc == 0
    head, vals = out.read_text().splitlines()[:2]
    d = dict(zip(head.split(","), vals.split(",")))
    assert float(d["coordination_number"]) == pytest.approx(0.8)
    assert int(d["n_contacts"]) == 2 and int(d["n_bridges"]) == 1
    for name in ("c.png", "b.png", "h.png"):
        assert (tmp_path / name).stat().st_size > 1000
    assert main(["forces", str(pairs), "--stats", str(out)]) == 2  # exists, no --force


def test_pack_bridge_history_named_from_the_log(tmp_path: Path):
    # wet model of the pack: history = liquid_bridge, then tangential lsd, then rolling lsd,
    # in LIGGGHTS' registration order (surface, normal, cohesion, tangential, rolling)
    info, names = wet_pack_history_names(tmp_path, "pos id force history delta")
    assert names[:8] == (
        "lb_state",
        "lb_beta",
        "lb_slope",
        "lb_volume",
        "lb_drupt",
        "lb_fstatic",
        "lb_fviscous",
        "lb_step",
    )
    n_hist = len(names)
    # pairs: (1,2) dry contact; (1,3) touching with a bridge of 0.15 + 0.05 N, contact 1 N
    # (so F.n = -1 + 0.2 = -0.8); (2,4) separated bridge 0.01 N static only
    spec = [
        (1, 2, (-2.0, 0, 0), 0, 0.0, 0.0),
        (1, 3, (0, 0, -0.8), 1, 0.15, 0.05),
        (2, 4, (0, 0, 0.01), 1, 0.01, 0.0),
    ]
    rows = []
    for i, j, f, state, fs, fv in spec:
        xi, xj = POS[i - 1], POS[j - 1]
        hist = [state, 0.3, 0, 1e-12, 1e-4, fs, fv, 7] + [0.0] * (n_hist - 8)
        rows.append(
            [*xi, *xj, i, j, 0, *f, *hist, RAD[i - 1] + RAD[j - 1] - np.linalg.norm(xj - xi)]
        )
    p = write_text_dump(
        tmp_path / "pairs_100.dump",
        [
            {
                "step": 100,
                "data": np.array(rows),
                "columns": [f"c_pgl[{k}]" for k in range(1, 12 + n_hist + 2)],
            }
        ],
        label="ENTRIES",
    )
    pf = next(iter_pair_frames([p], None, info.pair_computes, names))
    assert pf.values["lb_fstatic"][1] == 0.15 and pf.values["lsd_roll_step"][0] == 0.0
    pp, _ = write_inputs(tmp_path)
    net = build_networks(pf, next(iter_particle_frames([pp])))  # bridge force found by itself
    assert net.bridges_complete and net.bridges.n == 2
    np.testing.assert_allclose(net.bridges.force, [0.2, 0.01], rtol=1e-9)
    np.testing.assert_allclose(net.contacts.force, [2.0, 1.0], rtol=1e-9)


def test_pair_written_by_two_mpi_ranks_counts_once(tmp_path: Path):
    # under MPI (newton off) both ranks write a pair that spans them, once as (i, j) and once
    # as (j, i): the network must be the same as from the single-rank dump
    (tmp_path / "one").mkdir()
    (tmp_path / "two").mkdir()
    _, single = write_inputs(tmp_path / "one")
    pp, doubled = write_inputs(tmp_path / "two", pairs=PAIRS + [(2, 1, (2.0, 0, 0))])
    one = next(iter(iter_pair_frames([single])))
    two = next(iter(iter_pair_frames([doubled])))
    assert two.n == one.n == len(PAIRS)
    stats_one = network_stats(build_networks(one, next(iter_particle_frames([pp]))))
    stats_two = network_stats(build_networks(two, next(iter_particle_frames([pp]))))
    assert stats_two == stats_one


def test_leading_part_of_the_history_block_is_named(tmp_path: Path):
    # the wet drum case dumps only the first 8 history values (the bridge's) of its compute
    info, names = wet_pack_history_names(
        tmp_path, "pos id force force_normal force_tangential history"
    )
    xi, xj = POS[1], POS[3]
    row = [*xi, *xj, 2, 4, 0, 0, 0, 0.01, 0, 0, 0.01, 0, 0, 0] + [
        1,
        0.3,
        0,
        1e-12,
        1e-4,
        0.01,
        0.0,
        7,
    ]
    p = write_text_dump(
        tmp_path / "pairs_100.dump",
        [
            {
                "step": 100,
                "data": np.array([row]),
                "columns": [f"c_pgl[{k}]" for k in range(1, 18 + 8 + 1)],
            }
        ],
        label="ENTRIES",
    )
    pf = next(iter_pair_frames([p], None, info.pair_computes, names))
    assert pf.values["lb_fstatic"][0] == 0.01 and pf.values["lb_step"][0] == 7
