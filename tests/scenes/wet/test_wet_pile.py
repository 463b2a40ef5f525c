"""Wet pile of 1000 spheres with cohesion liquid_bridge: decomposition independence and restart.

Independent expectations: the bridge state of a pair is a function of its own history and
position only, so the number of bridges and their total force at a fixed step must not depend on
the number of MPI ranks; and a restart must reproduce every bridge exactly.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from wet_scene_tools import run_expect_error

HERE = Path(__file__).resolve().parent
PILE = HERE / "pile.in"

# Tolerance: 1 and 2 ranks sum the forces of a particle in a different order, so trajectories
# differ by round-off (1e-16 per operation) that grows in the chaotic pile; after 1500 steps the
# kinetic energy differs in the 12th digit. Bridge counts are integers and must be equal;
# the total static bridge force is compared to 1e-9 relative (>1000x the observed difference).
RTOL_FORCE = 1e-9


def read_pairs(path: Path) -> dict[tuple[int, int], np.ndarray]:
    lines = path.read_text().splitlines()
    n = int(lines[3])
    out = {}
    for row in lines[9 : 9 + n]:
        v = np.array(row.split(), dtype=float)
        i, j = int(v[0]), int(v[1])
        if v[2] == 1.0:  # lb_state: bridges only
            out[(min(i, j), max(i, j))] = v[2:]
    return out


def test_pile_same_bridges_on_1_and_2_ranks(run_liggghts):
    vars_ = {"nsteps": 1500, "out": "p", "mode": 0, "lb": 1}
    one = run_liggghts(PILE, vars_, np=1, subdir="np1")
    two = run_liggghts(PILE, vars_, np=2, subdir="np2")
    assert one.results["bridges"] > 3000  # pair bridges count twice, wall bridges once
    assert one.results["pair_bridges"] > 1000
    assert one.results["bridges"] == two.results["bridges"]
    assert one.results["pair_bridges"] == two.results["pair_bridges"]
    assert two.results["fstatic"] == pytest.approx(one.results["fstatic"], rel=RTOL_FORCE)


def test_restart_keeps_every_bridge_and_its_state(run_liggghts):
    first = run_liggghts(PILE, {"nsteps": 1000, "out": "p", "mode": 0, "lb": 1}, subdir="first")
    prefix = first.workdir / "p"
    second = run_liggghts(PILE, {"nsteps": 0, "out": prefix, "mode": 1, "lb": 1}, subdir="second")
    before = read_pairs(first.file("p_0.pairs"))
    after = read_pairs(Path(f"{prefix}_1.pairs"))
    assert len(before) > 1000
    assert set(before) == set(after)
    for key, hist in before.items():
        np.testing.assert_array_equal(after[key], hist, err_msg=f"pair {key}")
    assert second.results["bridges"] == first.results["bridges"]


@pytest.mark.parametrize("content", [-0.01, 0.5])
def test_liquid_content_outside_the_pendular_range_is_refused(tmp_path, content):
    out = run_expect_error(
        PILE, {"nsteps": 0, "out": "p", "mode": 0, "lb": 1, "content": content}, tmp_path
    )
    assert "ERROR: cohesion liquid_bridge: liquidContent" in out
    assert "[0, 0.2]" in out
