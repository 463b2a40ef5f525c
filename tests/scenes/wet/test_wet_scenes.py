"""Two-particle and sphere-wall liquid-bridge scenes with the pack's LIGGGHTS (cohesion
liquid_bridge).

References are independent of LIGGGHTS: the standalone evaluator (same kernel, tested against the
exact Young-Laplace bridge in tests/python) and the Lian et al. (1993) rupture distance.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from wet_scene_tools import col, evaluator_forces, read_pair_dump, run_expect_error

HERE = Path(__file__).resolve().parent
SCENE = HERE / "two_particles.in"

GAMMA, THETA, VOLUME = 0.072, 20.0, 1e-11
D_RUPT = (1.0 + 0.5 * math.radians(THETA)) * VOLUME ** (1.0 / 3.0)


def base_vars(**kw):
    v = {
        "r1": 1e-3,
        "r2": 2e-3,
        "theta_deg": THETA,
        "gamma": GAMMA,
        "mu": 0.0,
        "dmin": 1e-5,
        "volume": VOLUME,
        "v_out": 0.05,
        "v_in": -0.05,
        "n_out": 6000,
        "n_in": 3000,
        "dt": 1e-6,
        "wall": 0,
        "mesh": "none",
        "spectator": 0,
        "g3": 1e-5,
        "every": 100,
        "skin": 5e-4,
    }
    v.update(kw)
    return v


def pair_series(run, i=1, j=2):
    """step, gap d = -delta, F_static, F_viscous, state, force along x on i for pair (i, j)."""
    rows = []
    for step, e in read_pair_dump(run.file("pairs.dump")):
        for r in e:
            if {int(r[col("id_i")]), int(r[col("id_j")])} == {i, j}:
                rows.append(
                    [
                        step,
                        -r[col("delta")],
                        r[col("lb_fstatic")],
                        r[col("lb_fviscous")],
                        r[col("lb_state")],
                        r[col("fx")] * (1 if int(r[col("id_i")]) == i else -1),
                        r[col("lb_drupt")],
                    ]
                )
    return np.array(rows)


def test_quasi_static_pull_off_curve_formation_and_rupture(run_liggghts):
    run = run_liggghts(SCENE, base_vars(spectator=1))
    s = pair_series(run)
    gap, fs, state = s[:, 1], s[:, 2], s[:, 4]
    assert state[0] == 1.0 and gap[0] <= 0.0, "bridge must form on contact"
    assert s[0, 6] == pytest.approx(D_RUPT, rel=1e-12)
    alive = state == 1.0
    ref, _ = evaluator_forces(1e-3, 2e-3, gap[alive], THETA, VOLUME, GAMMA)
    np.testing.assert_allclose(fs[alive], ref, rtol=1e-7)
    apart = alive & (gap > 0.0)
    assert apart.sum() > 40
    # out of contact the whole pair force is the bridge (attractive: +x on particle 1)
    np.testing.assert_allclose(s[apart, 5], fs[apart], rtol=1e-9)
    assert gap[alive].max() <= D_RUPT
    # after rupture: force exactly zero, also on the way back to d = D/2 < D_rupt (no contact)
    p = np.loadtxt(run.file("particles.txt"))
    t_rupt = D_RUPT / (0.05 * 1e-6)  # prescribed motion: d = v_out t in phase 1
    after = p[:, 0] > t_rupt + 1
    assert after.sum() > 30
    assert np.all(p[after, 2] == 0.0) and np.all(p[after, 3] == 0.0)
    assert np.all(p[p[:, 0] < t_rupt - 1, 3] == 1.0)
    # the spectator sits at 1e-5 m < D_rupt from particle 1 and never touched it: no bridge
    assert np.all(p[:, 4] == 0.0) and np.all(p[:, 5] == 0.0)


def test_constant_speed_viscous_force_and_d_min_clamp(run_liggghts):
    v, dt, dmin, mu = 0.01, 1e-7, 1e-5, 0.1
    # out to d = 3e-5 and back to contact (d = 0 at the last step)
    n = int(round(3e-5 / (v * dt)))
    run = run_liggghts(
        SCENE, base_vars(mu=mu, dmin=dmin, v_out=v, v_in=-v, n_out=n, n_in=n, dt=dt, every=500)
    )
    s = pair_series(run)
    step, gap, fs, fv = s[:, 0], s[:, 1], s[:, 2], s[:, 3]
    out = (step > 0) & (step <= n)  # at step 0 (setup) fix move has not set the velocity yet
    back = (step > n) & (step < 2 * n)
    # the model's implicit force c v_n/(1 + c dt/m*) (one bridge per particle, m* of the pair)
    m1, m2 = (2500 * 4 / 3 * math.pi * r**3 for r in (1e-3, 2e-3))
    meff = m1 * m2 / (m1 + m2)
    for sel, vn in ((out, v), (back, -v)):
        ref_s, ref_v = evaluator_forces(
            1e-3, 2e-3, gap[sel], THETA, VOLUME, GAMMA, mu=mu, vn=vn, dmin=dmin, dt=dt, meff=meff
        )
        np.testing.assert_allclose(fv[sel], ref_v, rtol=1e-7)
        np.testing.assert_allclose(fs[sel], ref_s, rtol=1e-7)
    assert np.all(fv[out] > 0.0) and np.all(fv[back] < 0.0)  # opposes the relative motion
    # clamp: inside d_min the viscous force stays near its d_min value instead of growing as 1/d
    r_star = 1e-3 * 2e-3 / 3e-3
    near = out & (gap > 0.0) & (gap < 0.3 * dmin)
    assert near.sum() >= 3
    lub = 6 * math.pi * mu * r_star**2 * v / gap[near]
    assert np.all(fv[near] < 0.35 * lub)
    assert np.all(fv[near] <= 6 * math.pi * mu * r_star**2 * v / dmin)


@pytest.mark.parametrize("wall", [1, 2])
def test_sphere_wall_bridge_pull_off(run_liggghts, tmp_path, wall):
    mesh = "none"
    if wall == 2:
        xw = 1e-3 - 1e-9
        mesh = tmp_path / "plane_x.stl"
        a = 0.005
        pts = [(xw, -a, -a), (xw, a, -a), (xw, a, a), (xw, -a, a)]
        tri = [(pts[0], pts[2], pts[1]), (pts[0], pts[3], pts[2])]
        lines = ["solid p"]
        for t in tri:
            lines += ["facet normal -1 0 0", "outer loop"] + [
                f"vertex {x:.12g} {y:.12g} {z:.12g}" for x, y, z in t
            ]
            lines += ["endloop", "endfacet"]
        mesh.write_text("\n".join(lines + ["endsolid p"]) + "\n")
    run = run_liggghts(SCENE, base_vars(wall=wall, mesh=mesh, n_in=1000))
    p = np.loadtxt(run.file("particles.txt"))
    gap, fx, nb = p[:, 1], p[:, 2], p[:, 3]
    alive = nb == 1.0
    assert alive[0], "bridge must form on contact with the wall"
    sel = alive & (gap > 0.0)
    assert sel.sum() > 30
    ref, _ = evaluator_forces(1e-3, math.inf, gap[sel], THETA, VOLUME, GAMMA)
    np.testing.assert_allclose(fx[sel], ref, rtol=1e-7)
    assert gap[alive].max() <= D_RUPT
    gone = gap > D_RUPT
    assert gone.sum() > 10 and np.all(fx[gone] == 0.0) and np.all(nb[gone] == 0.0)


def test_setup_reports_the_dashpot_number_at_the_papers_values_without_a_warning(run_liggghts):
    """Gao et al. (2011): mu = 0.1 Pa s, d_min = 10 um, dt = 2e-4 s, 2 mm glass beads. Independent
    value: c = 6 pi mu R*^2/d_min, m* = m/2, c dt/m* = 6 pi 0.1 (0.5e-3)^2/1e-5 * 2e-4 /
    (2500 pi/6 (2e-3)^3 / 2). The viscous force is implicit: reported, no stability warning."""
    m_star = 2500 * math.pi / 6 * (2e-3) ** 3 / 2
    expected = 6 * math.pi * 0.1 * (0.5e-3) ** 2 / 1e-5 * 2e-4 / m_star
    assert expected == pytest.approx(1.80, abs=0.005)
    run = run_liggghts(
        SCENE, base_vars(r1=1e-3, r2=1e-3, mu=0.1, dmin=1e-5, dt=2e-4, n_out=0, n_in=0)
    )
    assert f"c*dt/m* = {expected:.3g} (types 1-1); implicit, stable at any dt" in run.output
    assert not any(ln.startswith("WARNING") and "viscous" in ln for ln in run.output.splitlines())


@pytest.mark.parametrize(
    "override, name",
    [
        ({"gamma": -0.1}, "surfaceTension"),
        ({"mu": -1.0}, "fluidViscosity"),
        ({"dmin": 0.0}, "minSeparationDistance"),
        ({"volume": 0.0}, "liquidBridgeVolume"),
        ({"theta_deg": 95.0}, "contactAngle"),
    ],
)
def test_bad_parameters_stop_liggghts_naming_the_parameter(tmp_path, override, name):
    out = run_expect_error(SCENE, base_vars(n_out=0, n_in=0, **override), tmp_path)
    assert f"ERROR: cohesion liquid_bridge: {name}" in out
