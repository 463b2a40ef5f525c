"""Stiff and extreme stability matrix (docs/stability.md), driving the pack's LIGGGHTS.

For every row of stability_matrix.rows() (one factor at a time around a base case):
  - at 0.5x the predicted largest safe dt the check lets the run go, the run stays finite and
    its energy behaves: conserved within ELASTIC_TOL for e = 1, never above its start value
    for dissipative contacts;
  - at 2x the check stops the run at setup, before any step (so before any NaN), and its
    message names the element predicted here and the largest safe dt predicted here.
The predictions are the closed forms of docs/stability.md coded again in stability_matrix.py.
Further, at the hard limit itself (check in warning mode): a dry sphere resting on a wall under
gravity settles at 0.9 t_crit and blows up at 1.1 t_crit, which is what the predicted
critical step claims; a wet one (implicit viscous bridge force) stays at rest at 1.1x and 4x the
explicit limit of the spring with the bridge dashpot in parallel.
"""

from __future__ import annotations

import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from stability_matrix import (
    DISSIPATIVE_TOL,
    ELASTIC_TOL,
    Row,
    critical_step,
    damping_ratio,
    limiting,
    predicted_terms,
    rows,
    run_row,
    sphere_mass,
)

SETUP_LINE = re.compile(
    r"check/timestep/lsd: dt = (\S+) s, critical step (\S+) s \(([^,]+), "
    r"([^)]*)\), dt/t_crit = (\S+) \(allowed (\S+)\), largest safe dt = (\S+) s: (\w+)"
)


def _ids(rs: list[Row]) -> list[str]:
    return [r.label for r in rs]


@pytest.mark.parametrize("row", rows(), ids=_ids(rows()))
def test_half_the_safe_step_runs_and_energy_behaves(row: Row, tmp_path: Path) -> None:
    oc = run_row(row, 0.5, tmp_path)
    assert oc.returncode == 0 and not oc.stopped, oc.output[-2000:]
    m = SETUP_LINE.search(oc.output)
    assert m, "the check printed no setup line:\n" + oc.output[-2000:]
    lim = limiting(predicted_terms(row))
    assert m.group(3).startswith(lim.name)
    assert m.group(4) == lim.types
    assert float(m.group(2)) == pytest.approx(lim.t_crit, rel=1e-5)
    assert float(m.group(7)) == pytest.approx(lim.safe, rel=1e-5)
    assert m.group(8) == "ok"
    assert oc.finite
    assert np.isfinite(oc.e_rel_max)
    if row.e == 1.0 and not row.oblique and not row.bridge:
        assert abs(oc.e_rel_end) < ELASTIC_TOL
        assert oc.e_rel_max < ELASTIC_TOL
    elif row.bridge:
        # the capillary force stores and returns energy that KE + spring energy do not count;
        # after rupture (or at rest in the bridge) nothing may have been gained
        assert oc.e_rel_end < DISSIPATIVE_TOL
    else:
        assert oc.e_rel_max < DISSIPATIVE_TOL
        assert oc.e_rel_end < DISSIPATIVE_TOL


@pytest.mark.parametrize("row", rows(), ids=_ids(rows()))
def test_twice_the_safe_step_is_stopped_before_any_step(row: Row, tmp_path: Path) -> None:
    oc = run_row(row, 2.0, tmp_path)
    lim = limiting(predicted_terms(row))
    assert oc.returncode != 0 and oc.stopped, oc.output[-2000:]
    err = next(ln for ln in oc.output.splitlines() if ln.startswith("ERROR: check/timestep/lsd"))
    assert f"exceeds the limit of the {lim.name}" in err
    assert lim.types in err
    safe = float(re.search(r"largest safe dt = (\S+) s", err).group(1))
    assert safe == pytest.approx(lim.safe, rel=1e-5)
    # stopped at setup: no integration step was written, nothing non-finite anywhere
    assert "nan" not in oc.output.lower()
    energy = tmp_path / "energy.txt"
    assert not energy.exists() or energy.read_text().strip() == ""


def _resting_on_wall(row: Row, multiple: float, tmp_path: Path) -> np.ndarray:
    """Sphere (r = 1 mm) released touching the wall x = 0 under gravity along -x at
    dt = multiple * (critical step of the sphere-wall normal element, m* = m, with the
    liquid-bridge dashpot c = 6 pi mu r^2 / d_min in parallel for a wet row). Returns rows of
    energy.txt (t, KE_t, KE_r, overlap); the check is in warning mode."""
    m = sphere_mass(row.r1)
    c = 2.0 * damping_ratio(row.e) * math.sqrt(row.kn * m)
    if row.bridge:
        c += 6.0 * math.pi * row.mu * row.r1**2 / row.dmin
    t_wall = critical_step(row.kn, c, m)
    oc = run_row(
        row,
        multiple,
        tmp_path,
        check="warn yes",
        dt=multiple * t_wall,
        nsteps=3000,
        grav=True,
        gap=0.0,
    )
    if multiple < 1.0 or row.bridge:
        assert oc.returncode == 0, oc.output[-2000:]
    # above the limit the sphere is thrown out of the box, after which LIGGGHTS stops
    # ("Atom types must start from 1" once no atom is left): energy.txt holds the history
    return np.loadtxt(tmp_path / "energy.txt", ndmin=2)


REST = Row("rest", "rest", e=0.5, wall=True, v0=0.0, mus=0.0, mur=0.0)
HARD_LIMIT_ROWS = [
    replace(REST, label="dry kn=1", kn=1.0),
    replace(REST, label="dry kn=1e3"),
    replace(REST, label="dry kn=1e6", kn=1e6),
]
# d_min well below the neck's rho2^2/(2 R*) (~0.1 mm here): the viscous term is then at its
# lubrication limit 6 pi mu R*^2/d_min
WET_REST_ROWS = [
    replace(REST, label="wet mu=10 dmin=1um", bridge=True, mu=10.0, dmin=1e-6),
    replace(REST, label="wet mu=0.1 dmin=1um", bridge=True, mu=0.1, dmin=1e-6),
]


@pytest.mark.parametrize("row", HARD_LIMIT_ROWS, ids=_ids(HARD_LIMIT_ROWS))
def test_predicted_critical_step_is_where_liggghts_becomes_unstable(
    row: Row, tmp_path: Path
) -> None:
    m = sphere_mass(row.r1)
    delta_g = m * 9.81 / row.kn  # static overlap under gravity alone [m]
    e_scale = m * 9.81 * delta_g  # energy scale of the rest state [J]
    below = _resting_on_wall(row, 0.9, tmp_path / "below")
    assert np.all(np.isfinite(below))
    assert below[-1, 1] < 1e-3 * e_scale
    assert below[-1, 3] == pytest.approx(delta_g, rel=0.02)
    above = _resting_on_wall(row, 1.1, tmp_path / "above")
    ke = above[:, 1]
    assert (not np.all(np.isfinite(ke))) or (
        np.max(ke) > 100.0 * np.max(below[:, 1]) and np.max(ke) > 10.0 * e_scale
    )


@pytest.mark.parametrize("row", WET_REST_ROWS, ids=_ids(WET_REST_ROWS))
def test_wet_rest_on_a_wall_stays_at_rest_beyond_the_explicit_dashpot_limit(
    row: Row, tmp_path: Path
) -> None:
    # _resting_on_wall's step unit is the explicit critical step of the spring with the bridge
    # dashpot c = 6 pi mu r^2/d_min in parallel; the implicit viscous force removes that limit:
    # at 1.1x and 4x it the sphere stays at rest on the wall (held by gravity and the bridge)
    m = sphere_mass(row.r1)
    e_scale = m * 9.81 * m * 9.81 / row.kn
    for multiple in (1.1, 4.0):
        run = _resting_on_wall(row, multiple, tmp_path / f"x{multiple}")
        assert np.all(np.isfinite(run)), multiple
        assert np.max(run[:, 1]) < e_scale, multiple  # the explicit force: > 10 e_scale
        assert run[-1, 1] < 1e-3 * e_scale, multiple
        assert np.all(run[1:, 3] > 0.0), multiple  # stays in contact


def _spinning_on_wall(multiple: float, tmp_path: Path) -> np.ndarray:
    """Frictionless sphere (mu_s = 0: no tangential element, so it spins freely) resting on the
    wall under gravity with the rolling element mu_r = 1 and an initial spin of 0.1 rad/s about a
    tangential axis, at dt = multiple * (critical step of the rolling spring-dashpot on the
    sphere's own inertia I = 2/5 m r^2, k_r = 2.25 mu_r^2 r^2 k_n, damping from e = 0.5).
    The spin is small enough that the rolling spring never reaches its cap mu_r r m g."""
    row = Row("spin", "spin", kn=1e3, e=0.5, wall=True, v0=0.0, mus=0.0, mur=1.0, w0=0.1)
    m, r = sphere_mass(row.r1), row.r1
    inertia = 0.4 * m * r * r
    k_r = 2.25 * row.mur**2 * r * r * row.kn
    c_r = 2.0 * damping_ratio(row.e) * math.sqrt(k_r * 1.4 * m * r * r)  # dashpot on (7/5) J
    t_roll = critical_step(k_r, c_r, inertia)
    # the normal element is far from its own limit at this step
    t_norm = critical_step(row.kn, 2.0 * damping_ratio(row.e) * math.sqrt(row.kn * m), m)
    assert multiple * t_roll < 0.5 * t_norm
    oc = run_row(
        row,
        multiple,
        tmp_path,
        check="warn yes",
        dt=multiple * t_roll,
        nsteps=3000,
        grav=True,
        gap=0.0,
    )
    assert oc.returncode == 0, oc.output[-2000:]
    return np.loadtxt(tmp_path / "energy.txt", ndmin=2)


def test_rolling_limit_is_the_free_rotation_one(tmp_path: Path) -> None:
    """The check takes the rolling spring on the free-rotation inertia (2/5) J (docs/stability.md);
    for a sphere free to spin on a wall that is the actual inertia, and the predicted step is
    where the spin stops decaying. Above it the slider caps the torque, so the spin does not
    diverge: it keeps chattering. (With the inertia (7/5) J of a sticking contact the predicted
    step would be sqrt(3.5) = 1.87 times longer, deep inside the chattering range.)"""
    e_rot0 = 0.5 * 0.4 * sphere_mass(1e-3) * 1e-6 * 0.1**2
    below = _spinning_on_wall(0.9, tmp_path / "below")
    assert np.all(np.isfinite(below))
    assert below[-1, 2] < 1e-3 * e_rot0
    above = _spinning_on_wall(1.1, tmp_path / "above")
    # grows to several times its start energy until the cap holds it, then a period-2 chatter
    # (the spin flips sign every step) that never decays
    assert np.max(above[:, 2]) > 5.0 * e_rot0
    assert np.mean(above[-100:, 2]) > 0.1 * e_rot0
