"""The viscous liquid bridge in LIGGGHTS (cohesion liquid_bridge, implicit viscous force) against
the analytic lubrication solution, static force off (lubrication.in).

Physics (independent of the code): the relative motion m* dv/dt = -c(d) v, d' = v gives
m* dv = -c dd, so a sphere approaching at speed w0 from the gap d0 comes to rest at the gap
d_rest with  m* w0 = int_{d_rest}^{d0} c(d) dd,  c the coefficient of Eq. (4) of Gao et al. (2011),
    c(d) = 1.5 pi mu rho2^4 / (d_c (d_c + rho2^2/(2 R*))^2),   d_c = max(d, d_min),
(-> 6 pi mu R*^2/d_c for a wide neck), with the neck radius rho2(d) of the bridge (from the
standalone evaluator). Sphere-wall: R* = r, m* = m; equal spheres: R* = r/2, m* = m/2.
Time steps from the dashpot number c_lub dt/m* = 0.1, 1, 10 (c_lub = 6 pi mu R*^2/d_min); the
explicit Eq. (4) force diverges beyond 2 (tests/cpp/test_liquid_bridge_implicit.cpp).
Velocity Verlet moves the first step with the velocity set at its start less half a kick, and
every later step with the half-step velocity u = (x_{k+1} - x_k)/dt: the rest gap is compared
with the analytic one from the state after the first step, (x_1, u_1/2).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from wet_scene_tools import run_evaluator

HERE = Path(__file__).resolve().parent
SCENE = HERE / "lubrication.in"
R, RHO, MU, DMIN, VOLUME, THETA = 1e-3, 2500.0, 0.1, 1e-5, 1e-11, 10.0
MASS = RHO * 4.0 / 3.0 * math.pi * R**3
BODY = {0: (R, MASS), 1: (0.5 * R, 0.5 * MASS)}  # mode -> (R*, m*)


def c_lub(rstar: float) -> float:
    return 6.0 * math.pi * MU * rstar**2 / DMIN


def neck(mode: int, gaps: np.ndarray) -> np.ndarray:
    r2 = math.inf if mode == 0 else R
    return np.array([run_evaluator(R, r2, float(g), THETA, VOLUME, 0.0)["rho2"] for g in gaps])


def eq4_c(rstar: float, rho2: np.ndarray, d: np.ndarray) -> np.ndarray:
    dc = np.maximum(d, DMIN)
    return 1.5 * math.pi * MU * rho2**4 / (dc * (dc + rho2**2 / (2.0 * rstar)) ** 2)


def _impulse(mode: int, d0: float) -> tuple[np.ndarray, np.ndarray]:
    """Gaps g in [0, d0] and int_g^{d0} c dd there (trapezoid on 2001 gaps, rho2 interpolated)."""
    rstar, _ = BODY[mode]
    g = np.linspace(0.0, d0, 2001)
    rho2 = np.interp(g, np.linspace(0.0, d0, 21), neck(mode, np.linspace(0.0, d0, 21)))
    c = eq4_c(rstar, rho2, g)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (c[1:] + c[:-1]) * np.diff(g))])
    return g, cum[-1] - cum


def reynolds_rest_gap(mode: int, d0: float, w0: float) -> float:
    """d_rest of m* w0 = int_{d_rest}^{d0} c dd: a sphere at gap d0 approaching at w0 comes to
    rest there."""
    g, left = _impulse(mode, d0)
    return float(np.interp(BODY[mode][1] * w0, left[::-1], g[::-1]))


def reynolds_speed_to_rest_at(mode: int, d0: float, d_rest: float) -> float:
    g, left = _impulse(mode, d0)
    return float(np.interp(d_rest, g, left)) / BODY[mode][1]


def run(
    run_liggghts,
    mode: int,
    x: float,
    d0: float,
    w0: float,
    nsteps: int,
    np_: int = 1,
    subdir: str = "run",
):
    rstar, meff = BODY[mode if mode < 2 else 1]
    dt = x * meff / c_lub(rstar)
    out = run_liggghts(
        SCENE,
        vars={
            "mode": mode,
            "r": R,
            "mu": MU,
            "dmin": DMIN,
            "volume": VOLUME,
            "kn": 0.5,
            "dt": dt,
            "d0": d0,
            "w0": w0,
            "nsteps": nsteps,
            "pgrid": "2 1 1" if np_ > 1 else "* * *",
        },
        np=np_,
        subdir=subdir,
    )
    traj = np.loadtxt(out.file("traj.txt"))
    # state after the first step: gap x_1 and the approach speed of that step (x_0 - x_1)/dt
    return traj, traj[0, 1], (d0 - traj[0, 1]) / dt


def _ke_never_grows(ke: np.ndarray) -> bool:
    return bool(np.all(np.diff(ke) <= 1e-12 * ke[0]))


@pytest.mark.parametrize("mode", [0, 1], ids=["wall", "pair"])
@pytest.mark.parametrize("x", [0.1, 1.0, 10.0])
def test_approach_in_the_clamp_range_rests_at_the_reynolds_gap_at_any_dashpot_number(
    run_liggghts, mode, x
):
    # d < d_min all the way: c nearly constant, the implicit force keeps m* du = -c dd per step
    rstar, meff = BODY[mode]
    d0 = 0.8 * DMIN
    c0 = float(eq4_c(rstar, neck(mode, np.array([0.4 * DMIN])), np.array([0.4 * DMIN]))[0])
    # travel ~0.4 d_min in all: the rest distance m* w0/c after the first step, which moves
    # dt u_1/2 with u_1/2 = w0 (1 - (x/2)/(1 + x)) (Verlet's half kick at the start)
    w0 = 0.4 * DMIN * c0 / meff / (1.0 + x * (2.0 + x) / (2.0 * (1.0 + x)))
    t, d1, u1 = run(run_liggghts, mode, x, d0, w0, nsteps=400)
    gap, w, ke, n1 = t[:, 1], t[:, 2], t[:, 3], t[:, 4]
    assert np.all(gap > 0.0)
    assert _ke_never_grows(ke)
    assert np.all(w[1:] >= -1e-12 * w0)  # never reverses: no sign flip
    assert abs(w[-1]) < 1e-6 * w0  # at rest
    assert np.all(n1[2:] == 1.0)
    expected = reynolds_rest_gap(mode, d1, u1)
    assert gap[-1] == pytest.approx(expected, abs=2e-3 * DMIN), (gap[-1], expected)


@pytest.mark.parametrize("mode", [0, 1], ids=["wall", "pair"])
def test_approach_through_the_lubrication_range_converges_to_the_reynolds_solution(
    run_liggghts, mode
):
    # from 2 d_min at the speed that rests at d_min/2: c grows as the gap closes, the force of
    # a step uses the gap at its start (first order, under-damped approach)
    d0 = 2.0 * DMIN
    w0 = reynolds_speed_to_rest_at(mode, d0, 0.5 * DMIN)
    err = {}
    for x in (0.1, 1.0):
        t, d1, u1 = run(run_liggghts, mode, x, d0, w0, nsteps=int(60 / x) + 400, subdir=f"x{x}")
        gap, ke = t[:, 1], t[:, 3]
        assert np.all(gap > 0.0) and _ke_never_grows(ke)
        err[x] = reynolds_rest_gap(mode, d1, u1) - gap[-1]
    assert 0.0 < err[0.1] < 0.03 * DMIN, err
    assert 0.0 < err[1.0] < 0.2 * DMIN, err
    assert err[1.0] > 5.0 * err[0.1]  # first order in the step


def test_chain_middle_sphere_counts_two_bridges_and_decays_monotonically_on_one_and_two_ranks(
    run_liggghts,
):
    # two end spheres approach the middle one symmetrically at c_lub dt/m* = 10: the middle
    # sphere's two bridges give n = 2 for both bridges (count of the previous step, sent to ghost
    # atoms); on 2 ranks (box cut at x = 0) the end spheres see the middle one as a ghost and the
    # trajectory is the same
    rstar, meff = BODY[1]
    # slow enough to stay clear of contact: with n = 2 the end sphere's bridge is damped as if its
    # particle had two bridges (the conservative factor 1/(1 + 2 c dt/m*))
    w0 = 0.04 * DMIN * c_lub(rstar) / meff / (1.0 + 10.0 * 12.0 / 22.0)
    t1, _, _ = run(run_liggghts, 2, 10.0, 0.8 * DMIN, w0, nsteps=200, subdir="np1")
    gap, w, ke, n1, n3 = t1[:, 1], t1[:, 2], t1[:, 3], t1[:, 4], t1[:, 5]
    assert np.all(n3[2:] == 2.0) and np.all(n1[2:] == 1.0)
    assert np.all(gap > 0.0) and _ke_never_grows(ke)
    assert np.all(w[1:] >= -1e-12 * w0) and abs(w[-1]) < 1e-6 * w0
    t2, _, _ = run(run_liggghts, 2, 10.0, 0.8 * DMIN, w0, nsteps=200, np_=2, subdir="np2")
    assert np.allclose(t2[:, 1:4], t1[:, 1:4], rtol=1e-9, atol=1e-12 * DMIN)
    assert np.all(t2[2:, 5] == 2.0)
