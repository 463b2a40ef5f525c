"""fix check/timestep/lsd in the two situations a setup-time check can miss (docs/stability.md):
beads that only exist after insertion, and speeds that grow during the run. Expected numbers are
computed here from the closed forms (stability_matrix.py) and free-fall kinematics."""

from __future__ import annotations

import math
import re
import subprocess
from pathlib import Path

import pytest
from stability_matrix import HERE, SKIN, critical_step, damping_ratio, liggghts_bin, sphere_mass


def _run(cwd: Path, **v: object) -> tuple[int, str]:
    cmd = [
        str(liggghts_bin()),
        "-in",
        str(HERE / "insert_and_fall.in"),
        "-log",
        "none",
        "-echo",
        "none",
    ]
    for k, x in v.items():
        cmd += ["-var", k, str(x)]
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, errors="replace", timeout=120)
    return p.returncode, p.stdout + p.stderr


def test_beads_still_to_be_inserted_are_checked_at_setup(tmp_path: Path) -> None:
    kn = 1000.0
    m = 0.5 * sphere_mass(1e-3)  # 2 mm template, pair with itself
    safe = 0.2 * critical_step(kn, 2.0 * damping_ratio(0.95) * math.sqrt(kn * m), m)
    rc, out = _run(tmp_path, mode=1, kn=kn, dt=1e-4, g=0, nsteps=100, every=10)
    assert rc != 0
    err = next(ln for ln in out.splitlines() if ln.startswith("ERROR: check/timestep/lsd"))
    assert "normal spring-dashpot, atom types 1-1" in err
    assert float(re.search(r"largest safe dt = (\S+) s", err).group(1)) == pytest.approx(
        safe, rel=1e-5
    )
    rc, out = _run(tmp_path, mode=1, kn=kn, dt=0.5 * safe, g=0, nsteps=100, every=10)
    assert rc == 0, out[-2000:]
    assert "RESULT atoms=20" in out  # the run did insert them


def test_speed_growing_during_the_run_is_caught_by_the_recheck(tmp_path: Path) -> None:
    g, dt, every = 1000.0, 2.4e-5, 10  # failing from step 434.03 on: not at a check boundary
    # free fall from rest: v = g n dt after n steps; the check takes v_rel = 2 v and needs
    # v_rel dt < skin (lists checked every step): first failing re-check step
    n_fail = every * math.ceil(SKIN / (2.0 * g * dt * dt) / every)
    rc, out = _run(tmp_path, mode=2, kn=1000, dt=dt, g=g, nsteps=2000, every=every)
    assert rc != 0
    err = next(ln for ln in out.splitlines() if ln.startswith("ERROR: check/timestep/lsd"))
    assert "neighbour-list travel" in err
    v_rel = float(re.search(r"relative speed (\S+) m/s", err).group(1))
    assert v_rel == pytest.approx(2.0 * g * n_fail * dt, rel=0.01)
