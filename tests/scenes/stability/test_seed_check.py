"""The check on the wet parameters of Gao et al. (2011) ("it must fire as designed").

Paper: glass beads of 2 and 4 mm (2500 kg/m^3), mu = 0.1 Pa s, d_min = 10 um, dt = 2e-4 s; its
liquid-bridge dashpot c = 6 pi mu R*^2/d_min gives c dt/m* = 1.8 for bead pairs and, with R* = r
and m* = m, 3.6 for a bead on a wall: beyond the explicit limit 2, but the pack integrates the
viscous force implicitly (kernels/liquid_bridge_toroidal.h), so the check does not limit dt by it
and the model only reports c dt/m*. The paper gives no k_n: with the drum cases' 2000 N/m the
normal spring limits; with a spring soft enough for the paper's dt (10 N/m) the run goes.
Expected numbers are computed here.
"""

from __future__ import annotations

import math
import re
import subprocess
from pathlib import Path

import pytest
from stability_matrix import HERE, SPRING_FRACTION, critical_step, damping_ratio, liggghts_bin

RHO, MU, DMIN, DT, E = 2500.0, 0.1, 1e-5, 2e-4, 0.95
M_SMALL = RHO * 4.0 / 3.0 * math.pi * 1e-3**3


def _run(kn: float, cwd: Path, check: str = "warn no", wall: int = 1) -> tuple[int, str]:
    cmd = [
        str(liggghts_bin()),
        "-in",
        str(HERE / "seed_wet.in"),
        "-log",
        "none",
        "-echo",
        "none",
        "-var",
        "kn",
        str(kn),
        "-var",
        "check",
        check,
        "-var",
        "wall",
        str(wall),
    ]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors="replace", timeout=120)
    return p.returncode, p.stdout + p.stderr


def _pair_spring_step(kn: float) -> float:
    m = 0.5 * M_SMALL  # 2 mm bead pair
    return critical_step(kn, 2.0 * damping_ratio(E) * math.sqrt(kn * m), m)


def _dashpot_number(rstar: float, meff: float) -> float:
    return 6.0 * math.pi * MU * rstar**2 / DMIN * DT / meff


@pytest.mark.parametrize("wall", [1, 0], ids=["wall", "beads only"])
def test_papers_wet_step_with_a_soft_spring_runs_the_bridge_dashpot_being_implicit(
    tmp_path: Path, wall: int
) -> None:
    rc, out = _run(10.0, tmp_path, wall=wall)
    assert rc == 0, out[-2000:]
    line = next(ln for ln in out.splitlines() if ln.startswith("check/timestep/lsd: dt = 0.0002 s"))
    assert "normal spring-dashpot" in line and ": ok" in line
    assert "liquid-bridge" not in line
    pair = _dashpot_number(0.5e-3, 0.5 * M_SMALL)
    assert pair == pytest.approx(1.8, abs=0.01)
    assert f"c*dt/m* = {pair:.3g} (types 1-1); implicit, stable at any dt" in out
    if wall:
        at_wall = _dashpot_number(1e-3, M_SMALL)
        assert at_wall == pytest.approx(3.6, abs=0.02)
        assert f"c*dt/m* = {at_wall:.3g} (types 1-0 = wall); implicit, stable at any dt" in out
    assert not any(
        ln.startswith("WARNING") and ("viscous" in ln or "check/timestep" in ln)
        for ln in out.splitlines()
    )


def test_seed_wet_with_the_drum_stiffness_is_stopped_by_the_normal_spring(tmp_path: Path) -> None:
    rc, out = _run(2000.0, tmp_path)
    assert rc != 0
    err = next(ln for ln in out.splitlines() if ln.startswith("ERROR: check/timestep/lsd"))
    assert "exceeds the limit of the normal spring-dashpot, atom types 1-1" in err
    m = 0.5 * M_SMALL
    t = critical_step(2000.0, 2.0 * damping_ratio(E) * math.sqrt(2000.0 * m), m)
    ratio = float(re.search(r"dt/t_crit = (\S+) >", err).group(1))
    assert ratio == pytest.approx(DT / t, rel=1e-2)


def test_warn_yes_turns_the_error_into_a_warning(tmp_path: Path) -> None:
    rc, out = _run(2000.0, tmp_path, check="warn yes")
    assert rc == 0, out[-2000:]
    assert any(
        ln.startswith("WARNING: check/timestep/lsd") and "normal spring-dashpot" in ln
        for ln in out.splitlines()
    )


def test_same_verdict_on_two_mpi_ranks(tmp_path: Path) -> None:
    # the per-type masses and radii are MPI reductions: with the two beads on different ranks
    # (grid 2 x 1 x 1 splits the box at x = 0 between them) the verdict is the same
    import os
    import shutil

    mpirun = shutil.which("mpirun")
    assert mpirun, "mpirun not found (openmpi-bin)"
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = [
        mpirun,
        "-np",
        "2",
        "--oversubscribe",
        str(liggghts_bin()),
        "-in",
        str(HERE / "seed_wet.in"),
        "-log",
        "none",
        "-echo",
        "none",
        "-var",
        "kn",
        "2000",
        "-var",
        "pgrid",
        "2 1 1",
    ]
    p = subprocess.run(
        cmd, cwd=tmp_path, capture_output=True, text=True, errors="replace", timeout=120, env=env
    )
    out = p.stdout + p.stderr
    assert p.returncode != 0
    err = next(ln for ln in out.splitlines() if ln.startswith("ERROR: check/timestep/lsd"))
    safe = float(re.search(r"largest safe dt = (\S+) s", err).group(1))
    assert safe == pytest.approx(SPRING_FRACTION * _pair_spring_step(2000.0), rel=1e-5)
