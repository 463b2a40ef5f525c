"""The check on the paper's own wet parameters (it must fire as designed).

The paper (Gao et al. 2011): glass beads of 2 and 4 mm (2500 kg/m^3), mu = 0.1 Pa s,
d_min = 10 um, dt = 2e-4 s; its liquid-bridge dashpot c = 6 pi mu R*^2/d_min gives
c dt/m* = 1.8 for bead pairs (docs/stability.md) and, with R* = r and m* = m, 3.6 for a bead on a
wall, above the explicit limit 2. The paper gives no k_n: with the drum cases' 2000 N/m the
normal spring already limits; with a spring soft enough for the paper's dt (10 N/m) the
bridge dashpot at the wall is what stops the run. Expected numbers are computed here.
"""
from __future__ import annotations

import math
import re
import subprocess
from pathlib import Path

import pytest

from stability_matrix import HERE, VISCOUS_FRACTION, critical_step, damping_ratio, liggghts_bin

RHO, MU, DMIN, DT, E = 2500.0, 0.1, 1e-5, 2e-4, 0.95
M_SMALL = RHO * 4.0 / 3.0 * math.pi * 1e-3 ** 3


def _run(kn: float, cwd: Path, check: str = "warn no", wall: int = 1) -> tuple[int, str]:
    cmd = [str(liggghts_bin()), "-in", str(HERE / "seed_wet.in"), "-log", "none", "-echo", "none",
           "-var", "kn", str(kn), "-var", "check", check, "-var", "wall", str(wall)]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors="replace", timeout=120)
    return p.returncode, p.stdout + p.stderr


def _seed_wall_bridge_step(kn: float) -> float:
    m = M_SMALL                                   # bead on a wall: m* = m, R* = r
    c_n = 2.0 * damping_ratio(E) * math.sqrt(kn * m)
    c_v = 6.0 * math.pi * MU * 1e-3 ** 2 / DMIN
    assert c_v * DT / m == pytest.approx(3.6, abs=0.01)
    return critical_step(kn, c_n + c_v, m)


def test_seed_wet_with_a_soft_spring_is_stopped_by_the_bridge_dashpot_at_the_wall(tmp_path: Path) -> None:
    rc, out = _run(10.0, tmp_path)
    assert rc != 0
    err = next(l for l in out.splitlines() if l.startswith("ERROR: check/timestep/lsd"))
    assert "exceeds the limit of the liquid-bridge dashpot" in err
    assert "c dt/m* = 3.6 of 2" in err
    assert "atom type 1 - wall type 3" in err
    safe = float(re.search(r"largest safe dt = (\S+) s", err).group(1))
    assert safe == pytest.approx(VISCOUS_FRACTION * _seed_wall_bridge_step(10.0), rel=1e-5)
    assert safe < DT


def test_seed_wet_bead_pairs_alone_are_stopped_too(tmp_path: Path) -> None:
    # no wall: the pairs' c dt/m* = 1.8 is below the explicit limit 2 but above 1, where the
    # relative velocity flips sign every step: the check (viscous_fraction 0.5) stops it
    rc, out = _run(10.0, tmp_path, wall=0)
    assert rc != 0
    err = next(l for l in out.splitlines() if l.startswith("ERROR: check/timestep/lsd"))
    assert "liquid-bridge dashpot at d_min (c dt/m* = 1.8 of 2)" in err
    assert "atom types 1-1" in err
    m = 0.5 * M_SMALL
    t = critical_step(10.0, 2.0 * damping_ratio(E) * math.sqrt(10.0 * m) +
                      6.0 * math.pi * MU * 0.5e-3 ** 2 / DMIN, m)
    ratio = float(re.search(r"dt/t_crit = (\S+) >", err).group(1))
    assert ratio == pytest.approx(DT / t, rel=1e-2)
    assert ratio < 1.0                     # stable, but not accurate


def test_seed_wet_with_the_drum_stiffness_is_stopped_by_the_normal_spring(tmp_path: Path) -> None:
    rc, out = _run(2000.0, tmp_path)
    assert rc != 0
    err = next(l for l in out.splitlines() if l.startswith("ERROR: check/timestep/lsd"))
    assert "exceeds the limit of the normal spring-dashpot, atom types 1-1" in err
    m = 0.5 * M_SMALL
    t = critical_step(2000.0, 2.0 * damping_ratio(E) * math.sqrt(2000.0 * m), m)
    ratio = float(re.search(r"dt/t_crit = (\S+) >", err).group(1))
    assert ratio == pytest.approx(DT / t, rel=1e-2)


def test_warn_yes_turns_the_error_into_a_warning(tmp_path: Path) -> None:
    rc, out = _run(10.0, tmp_path, check="warn yes")
    assert rc == 0, out[-2000:]
    assert any(l.startswith("WARNING: check/timestep/lsd") and "liquid-bridge dashpot" in l
               for l in out.splitlines())


def test_same_verdict_on_two_mpi_ranks(tmp_path: Path) -> None:
    # the per-type masses and radii are MPI reductions: with the two beads on different ranks
    # (grid 2 x 1 x 1 splits the box at x = 0 between them) the verdict is the same
    import os
    import shutil
    mpirun = shutil.which("mpirun")
    assert mpirun, "mpirun not found (openmpi-bin)"
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = [mpirun, "-np", "2", "--oversubscribe", str(liggghts_bin()), "-in", str(HERE / "seed_wet.in"),
           "-log", "none", "-echo", "none", "-var", "kn", "10", "-var", "pgrid", "2 1 1"]
    p = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, errors="replace", timeout=120, env=env)
    out = p.stdout + p.stderr
    assert p.returncode != 0
    err = next(l for l in out.splitlines() if l.startswith("ERROR: check/timestep/lsd"))
    safe = float(re.search(r"largest safe dt = (\S+) s", err).group(1))
    assert safe == pytest.approx(VISCOUS_FRACTION * _seed_wall_bridge_step(10.0), rel=1e-5)
