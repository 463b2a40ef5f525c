"""Compressed dumps: `dump custom ... *.dump.gz` writes a gzip file (the build defines
LAMMPS_GZIP), and its content is the particles' state — checked against free fall under
gravity, which velocity Verlet integrates exactly (constant force)."""

from __future__ import annotations

import gzip
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
G, DT, EVERY = 9.81, 1e-4, 50


def _frame(path: Path) -> tuple[int, np.ndarray]:
    with path.open("rb") as fh:
        assert fh.read(2) == b"\x1f\x8b", f"{path.name} is not gzip-compressed"
    with gzip.open(path, "rt") as fh:
        lines = fh.read().splitlines()
    step = int(lines[lines.index("ITEM: TIMESTEP") + 1])
    start = next(i for i, s in enumerate(lines) if s.startswith("ITEM: ATOMS")) + 1
    return step, np.loadtxt(lines[start:], ndmin=2)


def test_gzip_particle_dump_holds_the_free_fall_state(run_liggghts) -> None:
    run = run_liggghts(HERE / "gzip_dump.in", vars={"dt": DT, "nsteps": 2 * EVERY, "every": EVERY})
    files = sorted(
        run.workdir.glob("particles_*.dump.gz"),
        key=lambda p: int(p.name.split("_")[1].split(".")[0]),
    )
    assert [p.name for p in files] == [f"particles_{s}.dump.gz" for s in (0, EVERY, 2 * EVERY)]
    for path in files:
        step, atoms = _frame(path)
        t = step * DT
        assert atoms.shape == (3, 8)
        np.testing.assert_allclose(atoms[:, 2], [-0.005, 0.0, 0.005], atol=1e-12)
        np.testing.assert_allclose(atoms[:, 4], -0.5 * G * t * t, rtol=1e-9, atol=1e-15)
        np.testing.assert_allclose(atoms[:, 7], -G * t, rtol=1e-9, atol=1e-15)
