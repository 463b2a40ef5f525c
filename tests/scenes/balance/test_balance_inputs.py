"""Bad input to fix balance/slab stops with a message that names the argument and what is
allowed (docs/drum-cases.md "MPI"); the physics of the fix is tested in
tests/scenes/lsd/test_lsd_scenes.py (bed on 1 vs 2 ranks) and tests/scenes/drum."""

from __future__ import annotations

from pathlib import Path

import pytest

SCENE = """\
units si
atom_style granular
boundary f f f
processors {grid}
region box block 0 0.01 0 0.01 0 0.01 units box
create_box 1 box
fix b all balance/slab {args}
run 0
"""

CASES = [
    # (id, processor grid, ranks, fix arguments, expected parts of the message)
    ("negative Nfreq", "* * *", 1, "-5 1.05", ["Nfreq", ">= 0"]),
    ("Nfreq not an integer", "* * *", 1, "1e3 1.05", ["Nfreq", "integer"]),
    ("thresh below one", "* * *", 1, "1000 0.9", ["thresh", ">= 1.0"]),
    (
        "unknown keyword",
        "* * *",
        1,
        "1000 1.05 weight atoms",
        ["unknown keyword 'weight'", "pair_cost"],
    ),
    ("bad axis", "* * *", 1, "1000 1.05 axis w", ["axis must be x, y or z"]),
    ("negative mesh cost", "* * *", 1, "1000 1.05 mesh_cost -1", ["mesh_cost", ">= 0"]),
    (
        "axis against the grid",
        "1 2 1",
        2,
        "1000 1.05 axis x",
        ["axis x given", "1 2 1", "cuts along y"],
    ),
]


@pytest.mark.parametrize("grid,np,args,parts", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_input_names_the_argument(run_liggghts, tmp_path: Path, grid, np, args, parts):
    script = tmp_path / "bad.in"
    script.write_text(SCENE.format(grid=grid, args=args))
    with pytest.raises(RuntimeError) as err:
        run_liggghts(script, np=np)
    for p in parts:
        assert p in str(err.value), str(err.value)[-1500:]
