"""The timed drum scene of the full-drum benchmark groups (benchmarks/scenes/drum_run.in) runs, and
its walls turn exactly when asked: one bead resting on the bottom of the shell is dragged along
the shell's surface velocity w x c = (-w R, 0, 0) by friction when the walls turn (-var rotate
1, the full/fullcg/fullmpi groups), and stays at rest when they do not (-var rotate 0, the
LAMMPS peer's setting)."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]
SCENE = REPO / "benchmarks" / "scenes" / "drum_run.in"
BINARY = Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts"))
D = 0.06  # m, drum diameter (the demo drum's)
RADIUS = 0.001  # m, one small bead (type 1)
STEPS = 400


def _state(path: Path) -> None:
    """A data file with one bead touching the bottom of the shell (overlap 1 um), at rest."""
    z = -(0.5 * D - RADIUS + 1e-6)
    h = 0.5 * D + 0.005
    path.write_text(
        "one bead on the shell\n\n1 atoms\n3 atom types\n\n"
        f"{-h} {h} xlo xhi\n-0.0085 0.0085 ylo yhi\n{-h} {h} zlo zhi\n\n"
        f"Atoms\n\n1 1 {2 * RADIUS} 2500.0 0.0 0.0 {z}\n"
    )


def _final_velocity(tmp_path: Path, rotate: int) -> np.ndarray:
    if not BINARY.exists():
        raise FileNotFoundError(f"{BINARY} not found: run `make build` or set LIGGGHTS_BIN")
    run = tmp_path / f"rotate{rotate}"
    run.mkdir()
    state = run / "state.data"
    _state(state)
    mesh = REPO / "meshes" / "drum_D60_L15.stl"
    args = {
        "casedir": REPO / "cases",
        "state": state,
        "D": D,
        "meshfile": mesh,
        "nsteps": STEPS,
        "pgrid": "1 1 1",
        "rotate": rotate,
        "dump_every": STEPS,
        "dump_dir": run,
    }
    cmd = [str(BINARY), "-echo", "none", "-log", str(run / "log.liggghts"), "-in", str(SCENE)]
    for k, v in args.items():
        cmd += ["-var", k, str(v)]
    proc = subprocess.run(cmd, cwd=run, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    lines = (run / f"particles_{STEPS}.dump").read_text().splitlines()
    header = lines[-2].split()[2:]  # ITEM: ATOMS id type radius x y z vx vy vz
    row = dict(zip(header, map(float, lines[-1].split())))
    return np.array([row["vx"], row["vy"], row["vz"]])


@pytest.mark.parametrize("rotate", [1, 0])
def test_walls_turn_only_when_asked(tmp_path: Path, rotate: int) -> None:
    v = _final_velocity(tmp_path, rotate)
    if rotate:
        # dragged along the bottom of the shell, which moves towards -x
        assert v[0] < -1e-6, v
    else:
        # nothing pushes it sideways: the bead stays at rest (up to the contact's settling)
        assert abs(v[0]) < 1e-12, v
    assert abs(v[1]) < 1e-12, v  # no force along the axis either way
