"""Helpers for the lsd LIGGGHTS scenes: find and run the binary, write a plane STL, and the
analytic quantities the scenes are compared with (derived from rigid-body mechanics and the
damped linear oscillator, never from the code under test)."""

from __future__ import annotations

import math
import os
import subprocess
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[2]
RHO = 2500.0  # kg/m^3, density used by every scene
G = 9.81  # m/s^2


def liggghts_bin() -> Path:
    """The pack's LIGGGHTS binary: $LIGGGHTS_BIN or build/liggghts in the repository."""
    return Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts"))


def run_scene(
    scene: str,
    variables: dict[str, object],
    cwd: Path,
    nprocs: int = 1,
    expect_error: bool = False,
    timeout: float = 300.0,
) -> str:
    """Run tests/scenes/lsd/<scene> with -var k v for every item; return stdout+stderr.

    Fails (AssertionError) if LIGGGHTS reports an error, unless expect_error."""
    exe = liggghts_bin()
    assert exe.exists(), f"LIGGGHTS binary not found at {exe} (set LIGGGHTS_BIN or build first)"
    cmd = [str(exe), "-in", str(HERE / scene), "-log", "none", "-echo", "none"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    if nprocs > 1:
        cmd = [
            "mpirun",
            "-np",
            str(nprocs),
            "--oversubscribe",
            "--mca",
            "mpi_yield_when_idle",
            "1",
        ] + cmd
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    proc = subprocess.run(
        cmd, cwd=cwd, capture_output=True, text=True, errors="replace", timeout=timeout, env=env
    )
    out = proc.stdout + proc.stderr
    if not expect_error:
        assert proc.returncode == 0 and "ERROR" not in out, out[-3000:]
    return out


def write_plane_stl(path: Path, half: float = 0.2, z: float = 0.0) -> Path:
    """Square plane |x|, |y| <= half at height z, normal +z, as two ASCII STL facets."""
    a, b, c, d = (-half, -half, z), (half, -half, z), (half, half, z), (-half, half, z)
    lines = ["solid plane"]
    for tri in ((a, b, c), (a, c, d)):
        lines += ["  facet normal 0 0 1", "    outer loop"]
        lines += [f"      vertex {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}" for p in tri]
        lines += ["    endloop", "  endfacet"]
    lines.append("endsolid plane")
    path.write_text("\n".join(lines) + "\n")
    return path


def sphere_mass(d: float) -> float:
    return RHO * math.pi / 6.0 * d**3


def damping_ratio(e: float) -> float:
    """Damping ratio of the linear oscillator whose restitution is e: ln e = -pi z/sqrt(1-z^2)."""
    le = math.log(e)
    return -le / math.sqrt(math.pi**2 + le**2)


def contact_duration(kn: float, meff: float, e: float) -> float:
    """Duration of a damped linear-oscillator contact, pi / sqrt(k/m - (gamma/2m)^2)."""
    z = damping_ratio(e)
    gamma = 2.0 * z * math.sqrt(kn * meff)
    return math.pi / math.sqrt(kn / meff - (gamma / (2.0 * meff)) ** 2)


def load(path: Path) -> np.ndarray:
    return np.atleast_2d(np.loadtxt(path))


def crossing(
    t: np.ndarray, y: np.ndarray, start: int = 0, rising: bool = True
) -> tuple[float, int]:
    """First time after index `start` where y crosses 0 (upwards if rising), linearly
    interpolated."""
    s = y[start:]
    idx = np.nonzero((s[:-1] <= 0) & (s[1:] > 0) if rising else (s[:-1] > 0) & (s[1:] <= 0))[0]
    assert idx.size, "no zero crossing found"
    i = start + int(idx[0])
    f = y[i] / (y[i] - y[i + 1])
    return float(t[i] + f * (t[i + 1] - t[i])), i + 1
