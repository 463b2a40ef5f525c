"""The lsd contact model inside LIGGGHTS (build/liggghts), against independent expectations:
the damped linear oscillator, rigid-body mechanics of a solid sphere on a plane, and the
conservation laws. Every scene runs for a fraction of a second to a few seconds."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from lsd_scene_tools import (
    G,
    contact_duration,
    crossing,
    load,
    run_scene,
    sphere_mass,
    write_plane_stl,
)

KN_COLLISION = 1e4  # N/m
KN_PLANE = 1e5  # N/m
D = 0.002  # m
BED_SETTLE, BED_RUN = 5000, 1000  # steps of bed.in (1 and 2 MPI ranks)

# (label, d1, d2, wall): wall 0 = second sphere, 1 = primitive plane, 2 = STL mesh plane
HEAD_ON = [
    ("2+2mm", 0.002, 0.002, 0),
    ("2+4mm", 0.002, 0.004, 0),
    ("plane", 0.002, 0.002, 1),
    ("mesh", 0.002, 0.002, 2),
]


def _collision(
    tmp_path: Path, d1: float, d2: float, wall: int, e: float, steps_per_contact: float
) -> tuple[float, float, float, float]:
    """Return (measured e, measured duration, expected duration, max relative energy error)."""
    m1, m2 = sphere_mass(d1), sphere_mass(d2)
    meff = m1 if wall else m1 * m2 / (m1 + m2)
    tc = contact_duration(KN_COLLISION, meff, e)
    dt = tc / steps_per_contact
    v0 = 0.5
    gap0 = 10 * v0 * dt  # contact starts (and, as dt = tc/N, ends) on a step: no phase noise
    nsteps = int((gap0 / v0 + 1.3 * tc) / dt)
    write_plane_stl(tmp_path / "plane.stl", half=0.009)  # inside the +-10 mm box
    run_scene(
        "collision.in",
        {
            "d1": d1,
            "d2": d2,
            "kn": KN_COLLISION,
            "e": e,
            "dt": dt,
            "nsteps": nsteps,
            "v0": v0,
            "wall": wall,
            "out": "out.txt",
            "mesh": "plane.stl",
            "gap0": gap0,
        },
        tmp_path,
    )
    t, ov, vrel, en = load(tmp_path / "out.txt").T
    t_in, i = crossing(t, ov, 0, rising=True)
    t_out, _ = crossing(t, ov, i, rising=False)
    energy_error = float(np.max(np.abs(en - en[0])) / en[0])
    return vrel[-1] / v0, t_out - t_in, tc, energy_error


@pytest.mark.parametrize("label,d1,d2,wall", HEAD_ON, ids=[c[0] for c in HEAD_ON])
@pytest.mark.parametrize("e", [0.3, 0.7, 0.95])
def test_head_on_restitution_and_duration(tmp_path, label, d1, d2, wall, e):
    e_meas, duration, tc, _ = _collision(tmp_path, d1, d2, wall, e, 1000.0)
    assert e_meas == pytest.approx(e, rel=0.005), label
    assert duration == pytest.approx(tc, rel=0.01), label


@pytest.mark.parametrize("label,d1,d2,wall", [HEAD_ON[1], HEAD_ON[3]], ids=["2+4mm", "mesh"])
def test_elastic_collision_energy_error_is_small_and_second_order(tmp_path, label, d1, d2, wall):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    e1, _, _, err_coarse = _collision(tmp_path / "a", d1, d2, wall, 1.0, 2000.0)
    _, _, _, err_fine = _collision(tmp_path / "b", d1, d2, wall, 1.0, 4000.0)
    assert e1 == pytest.approx(1.0, abs=1e-6)
    assert err_coarse < 1e-6 and err_fine < 1e-6
    assert 3.0 < err_coarse / err_fine < 5.0  # velocity Verlet: error ~ dt^2


def _plane(tmp_path: Path, **kw) -> np.ndarray:
    """Run sphere_on_plane.in; returns rows of t x z vx vz wy wz (and vy wx: _plane_all)."""
    return _plane_all(tmp_path, **kw)[:, :7]


def _plane_all(tmp_path: Path, **kw) -> np.ndarray:
    """Run sphere_on_plane.in; returns rows of t x z vx vz wy wz vy wx."""
    m = sphere_mass(D)
    tc = math.pi * math.sqrt(m / KN_PLANE)
    gx, gz = kw.pop("gx", 0.0), kw.pop("gz", -1.0)
    v = {
        "d": D,
        "kn": KN_PLANE,
        "e": 0.5,
        "mus": 0.3,
        "mur": 0.0,
        "mutw": 0.0,
        "dt": tc / 50.0,
        "every": 1,
        "z0": D / 2 - m * G * abs(gz) / KN_PLANE,
        "vx0": 0.0,
        "wy0": 0.0,
        "wz0": 0.0,
        "gx": gx,
        "gz": gz,
        "wall": 1,
        "belt": 0.0,
        "spin": 0.0,
        "x0": 0.0,
        "mesh": "plane.stl",
        "out": "out.txt",
    }
    v.update(kw)
    if "t_end" in v:
        v["nsteps"] = int(v.pop("t_end") / v["dt"])
    write_plane_stl(tmp_path / "plane.stl", half=0.03)  # inside the box also when turning
    run_scene("sphere_on_plane.in", v, tmp_path)
    return load(tmp_path / "out.txt")


@pytest.mark.parametrize("wall", [1, 2], ids=["plane", "mesh"])
def test_sliding_sphere_starts_rolling_at_2v0_over_7mug(tmp_path, wall):
    mu, v0 = 0.3, 0.1
    t_roll = 2 * v0 / (7 * mu * G)
    t, x, z, vx, vz, wy, wz = _plane(tmp_path, wall=wall, mus=mu, vx0=v0, t_end=2 * t_roll).T
    c = D / 2 - 0.5 * (D / 2 - z)  # lever arm of the contact point, R - delta/2
    slip = vx - c * wy
    t_cross, i = crossing(t, -slip, 0, rising=True)
    assert t_cross == pytest.approx(t_roll, rel=0.01)
    assert vx[i] == pytest.approx(5 * v0 / 7, rel=0.01)
    assert vx[-1] == pytest.approx(5 * v0 / 7, rel=0.01)  # no rolling resistance: keeps rolling


def test_moving_mesh_velocity_enters_the_contact(tmp_path):
    # a sphere at rest put on a belt (mesh moving at U along x) is the sliding-to-rolling
    # problem seen from the belt: it ends rolling at 2U/7 after t = 2U/(7 mu g)
    mu, U = 0.3, 0.1
    t_roll = 2 * U / (7 * mu * G)
    t, x, z, vx, vz, wy, wz = _plane(tmp_path, wall=2, belt=U, mus=mu, t_end=2 * t_roll).T
    c = D / 2 - 0.5 * (D / 2 - z)
    slip = vx - c * wy - U
    t_cross, i = crossing(t, slip, 0, rising=True)
    assert t_cross == pytest.approx(t_roll, rel=0.01)
    assert vx[-1] == pytest.approx(2 * U / 7, rel=0.01)


@pytest.mark.parametrize("wall", [2, 3], ids=["mesh", "primitive_ang_vel"])
def test_rotating_wall_velocity_enters_the_contact(tmp_path, wall):
    # a sphere at rest at x0 on a plane (mesh turned by move/mesh, or primitive with ang_vel)
    # turning about +z at W: the wall under it moves at W x0 along +y, so sliding friction
    # accelerates it along +y at mu g and spins it up about +x at (5/2) mu g / R (torque
    # (-R z) x (F y) = R F x; speed << W x0, displacement << x0)
    mu, W, x0 = 0.3, 10.0, 0.02
    t_roll = 2 * W * x0 / (7 * mu * G)
    t, x, z, vx, vz, wy, wz, vy, wx = _plane_all(
        tmp_path, wall=wall, spin=2 * math.pi / W, x0=x0, mus=mu, t_end=0.3 * t_roll
    ).T
    sel = t > 0.05 * t_roll
    assert np.polyfit(t[sel], vy[sel], 1)[0] == pytest.approx(mu * G, rel=0.01)
    assert np.polyfit(t[sel], wx[sel], 1)[0] == pytest.approx(2.5 * mu * G / (D / 2), rel=0.01)
    assert np.max(np.abs(vx[sel])) < 0.01 * np.max(vy[sel])


def test_turning_primitive_cylinder_moves_at_its_surface_speed_at_the_contact(tmp_path):
    # a sphere at rest on the bottom of a cylinder of radius Rc turning about its axis at W
    # (ang_vel): the surface under it moves at U = W Rc along +y (at the contact point, not
    # W (Rc - r) at the sphere's centre), so the sphere slides, then rolls at 2U/7 from
    # t = 2U/(7 mu g) on (the belt problem; it moves a few um, so the bottom stays flat)
    mu, rc, U = 0.3, 0.02, 0.01
    W = U / rc
    t_roll = 2 * U / (7 * mu * G)
    t, x, z, vx, vz, wy, wz, vy, wx = _plane_all(
        tmp_path, wall=4, rcyl=rc, spin=2 * math.pi / W, mus=mu, t_end=3 * t_roll
    ).T
    assert vy[-1] == pytest.approx(2 * U / 7, rel=0.01)
    assert np.max(np.abs(vx)) < 1e-3 * U


def test_rolling_resistance_decelerates_at_5_7_mur_g_and_stops(tmp_path):
    mur, v0 = 0.05, 0.05
    a = 5.0 / 7.0 * mur * G
    t_stop = v0 / a
    delta = sphere_mass(D) * G / KN_PLANE
    t, x, z, vx, vz, wy, wz = _plane(
        tmp_path,
        mus=0.5,
        mur=mur,
        vx0=v0,
        wy0=v0 / (D / 2 - delta / 2),
        every=100,
        t_end=1.3 * t_stop,
    ).T
    sel = (t > 0.2 * t_stop) & (t < 0.8 * t_stop)
    slope = np.polyfit(t[sel], vx[sel], 1)[0]
    assert -slope == pytest.approx(a, rel=0.01)
    assert abs(vx[-1]) < 1e-3 * v0


def test_twisting_cap_stops_a_spinning_sphere_after_0_4_R_w0_over_mu_g(tmp_path):
    mutw, w0 = 0.05, 10.0
    t_expected = 0.4 * (D / 2) * w0 / (mutw * G)
    t, x, z, vx, vz, wy, wz = _plane(tmp_path, mus=0.5, mutw=mutw, wz0=w0, t_end=1.2 * t_expected).T
    t_cross, _ = crossing(t, -wz, 0, rising=True)
    assert t_cross == pytest.approx(t_expected, rel=0.01)


def test_sphere_released_under_a_load_below_the_slip_limits_comes_to_rest_and_does_not_creep(
    tmp_path,
):
    # gravity tilted by alpha, tan(alpha) = mu_r / 2: the tangential spring carries m g sin(alpha)
    # and the rolling spring its torque, both below their caps. Released touching (delta = 0),
    # off its static overlap delta_s = m g cos(alpha) / k_n, it settles within ~1e-3 s; a spring
    # that relaxed (a contact taken as new) would let it creep down the slope at
    # m g sin(alpha) / gamma_t ~ 4e-5 m/s.
    mur = 0.1
    alpha = math.atan(0.5 * mur)
    delta_s = sphere_mass(D) * G * math.cos(alpha) / KN_PLANE
    t, x, z, vx, vz, wy, wz = _plane(
        tmp_path,
        mus=0.35,
        mur=mur,
        mutw=mur,
        z0=D / 2,
        gx=math.sin(alpha),
        gz=-math.cos(alpha),
        nsteps=300000,
        every=10000,
    ).T
    late = t > t[-1] / 3
    assert z[-1] == pytest.approx(D / 2 - delta_s, abs=1e-3 * delta_s)
    assert np.ptp(x[late]) < 1e-3 * delta_s
    assert np.ptp(z[late]) < 1e-3 * delta_s


@pytest.mark.parametrize("factor,rolls", [(0.8, False), (1.25, True)], ids=["below", "above"])
def test_incline_holds_below_the_rolling_resistance_angle_and_rolls_above(tmp_path, factor, rolls):
    mur = 0.1
    alpha = factor * math.atan(mur)
    t, x, z, vx, vz, wy, wz = _plane(
        tmp_path,
        mus=0.5,
        mur=mur,
        mutw=mur,
        gx=math.sin(alpha),
        gz=-math.cos(alpha),
        nsteps=300000,
        every=1000,
    ).T
    late = t > t[-1] / 3
    if not rolls:
        assert np.ptp(x[late]) < 1e-9
    else:
        a = 5.0 / 7.0 * G * (math.sin(alpha) - mur * math.cos(alpha))
        slope = np.polyfit(t[late], vx[late], 1)[0]
        assert slope == pytest.approx(a, rel=0.01)


def test_oblique_collision_conserves_linear_and_angular_momentum(tmp_path):
    m1 = sphere_mass(0.002)
    dt = math.pi * math.sqrt(m1 / 1e4) / 200
    run_scene("oblique.in", {"dt": dt, "nsteps": 4000, "out": "state.txt"}, tmp_path)
    s = load(tmp_path / "state.txt")  # rows: atom1, atom2 before; atom1, atom2 after

    def momenta(rows):
        P = np.zeros(3)
        L = np.zeros(3)
        for m, r, *rest in rows:
            x, v, w = np.array(rest[0:3]), np.array(rest[3:6]), np.array(rest[6:9])
            P += m * v
            L += m * np.cross(x, v) + 0.4 * m * r * r * w
        return P, L

    P0, L0 = momenta(s[:2])
    P1, L1 = momenta(s[2:])
    assert not np.allclose(s[0, 5:8], s[2, 5:8])  # they did collide
    p_scale = np.abs(s[:2, 0] * np.linalg.norm(s[:2, 5:8], axis=1)).max()
    l_scale = np.abs(L0).max()
    assert np.max(np.abs(P1 - P0)) < 1e-10 * p_scale
    assert np.max(np.abs(L1 - L0)) < 1e-10 * l_scale


BAD_INPUTS = [
    # (description, replacements in sphere_on_plane.in variables, expected message parts)
    ("friction negative", {"mus": -0.1}, ["coefficientFriction", ">= 0", "tangential lsd"]),
    ("rolling friction negative", {"mur": -1}, ["coefficientRollingFriction", ">= 0"]),
    ("stiffness zero", {"kn": 0.0}, ["kn", "> 0"]),
    ("restitution above one", {"e": 1.5}, ["oefficientRestitution"]),
]


@pytest.mark.parametrize("label,bad,parts", BAD_INPUTS, ids=[b[0] for b in BAD_INPUTS])
def test_invalid_values_are_rejected_with_a_clear_message(tmp_path, label, bad, parts):
    m = sphere_mass(D)
    v = {
        "d": D,
        "kn": KN_PLANE,
        "e": 0.5,
        "mus": 0.3,
        "mur": 0.0,
        "mutw": 0.0,
        "dt": 1e-6,
        "every": 1,
        "nsteps": 10,
        "z0": D / 2 - m * G / KN_PLANE,
        "vx0": 0.0,
        "wy0": 0.0,
        "wz0": 0.0,
        "gx": 0.0,
        "gz": -1.0,
        "wall": 1,
        "belt": 0.0,
        "spin": 0.0,
        "x0": 0.0,
        "mesh": "none",
        "out": "out.txt",
    }
    v.update(bad)
    out = run_scene("sphere_on_plane.in", v, tmp_path, expect_error=True)
    assert "ERROR" in out
    for p in parts:
        assert p in out, out[-2000:]


def test_missing_property_names_the_property_and_the_keyword(tmp_path):
    scene = (Path(__file__).parent / "sphere_on_plane.in").read_text()
    scene = scene.replace("fix m3 all property/global coefficientFriction", "#")
    (tmp_path / "missing.in").write_text(scene)
    m = sphere_mass(D)
    v = {
        "d": D,
        "kn": KN_PLANE,
        "e": 0.5,
        "mus": 0.3,
        "mur": 0.0,
        "mutw": 0.0,
        "dt": 1e-6,
        "every": 1,
        "nsteps": 10,
        "z0": D / 2 - m * G / KN_PLANE,
        "vx0": 0.0,
        "wy0": 0.0,
        "wz0": 0.0,
        "gx": 0.0,
        "gz": -1.0,
        "wall": 1,
        "belt": 0.0,
        "spin": 0.0,
        "x0": 0.0,
        "mesh": "none",
        "out": "out.txt",
    }
    out = run_scene(str(tmp_path / "missing.in"), v, tmp_path, expect_error=True)
    assert "coefficientFriction" in out and "tangential lsd" in out, out[-2000:]


def _misspelt_scene(tmp_path: Path, check: str = "") -> tuple[str, Path]:
    """sphere_on_plane.in with coefficientTwistingFriction misspelt (an optional property, so
    LIGGGHTS alone would run with its default); `check`: keywords of fix check/timestep/lsd."""
    scene = (Path(__file__).parent / "sphere_on_plane.in").read_text()
    good = "fix m5 all property/global coefficientTwistingFriction"
    assert good in scene
    scene = scene.replace(good, "fix m5 all property/global coefficientTwistingFriciton")
    if check:
        scene = scene.replace(
            "pair_coeff      * *", f"pair_coeff      * *\nfix ts all check/timestep/lsd {check}"
        )
    (tmp_path / "misspelt.in").write_text(scene)
    m = sphere_mass(D)
    v = {
        "d": D,
        "kn": KN_PLANE,
        "e": 0.5,
        "mus": 0.3,
        "mur": 0.01,
        "mutw": 0.0,
        "dt": 1e-6,
        "every": 1,
        "nsteps": 10,
        "z0": D / 2 - m * G / KN_PLANE,
        "vx0": 0.0,
        "wy0": 0.0,
        "wz0": 0.0,
        "gx": 0.0,
        "gz": -1.0,
        "wall": 1,
        "belt": 0.0,
        "spin": 0.0,
        "x0": 0.0,
        "mesh": "none",
        "out": "out.txt",
    }
    return run_scene(str(tmp_path / "misspelt.in"), v, tmp_path, expect_error=not check), tmp_path


def test_misspelt_optional_property_stops_the_run_naming_it_and_the_close_match(tmp_path):
    out, _ = _misspelt_scene(tmp_path)
    assert "ERROR" in out
    line = next(ln for ln in out.splitlines() if "ERROR" in ln)
    assert "coefficientTwistingFriciton" in line, line
    assert "did you mean coefficientTwistingFriction" in line, line
    assert "unknown_properties warn" in line, line


def test_misspelt_property_with_unknown_properties_warn_runs_with_a_warning(tmp_path):
    out, cwd = _misspelt_scene(tmp_path, "unknown_properties warn")
    assert "WARNING" in out and "coefficientTwistingFriciton" in out, out[-2000:]
    assert len(load(cwd / "out.txt")) >= 10  # the run went on


def test_bed_gives_the_same_contacts_and_kinetic_energy_on_one_and_two_mpi_ranks(tmp_path):
    # 2028 beads fall from a loose lattice onto the floor and form a bed (the first contacts
    # appear at step ~3500, ~1000-2000 of them at step 6000, many across the boundary between
    # the two ranks). Two ranks sum forces in another order, so the states differ by round-off,
    # which the collisions amplify chaotically: measured, the kinetic energies of 1 and 2 ranks
    # agree to 1e-13 up to step 6000 and drift apart only later (2e-4 at step 10000). So after
    # 6000 steps the contact count must be identical and the kinetic energy agree to 1e-9; an
    # MPI defect (a lost ghost contact, a history that does not follow its pair, a wrong sign
    # of a flipped history) shows up at the first contacts across the boundary, far above that.
    res = []
    for n in (1, 2):
        run_scene(
            "bed.in",
            {"model": 1, "nsettle": BED_SETTLE, "nrun": BED_RUN, "out": f"bed{n}.txt"},
            tmp_path,
            nprocs=n,
        )
        res.append(load(tmp_path / f"bed{n}.txt")[0])
    (step1, nc1, ke1), (step2, nc2, ke2) = res
    assert step1 == step2 == BED_SETTLE + BED_RUN
    assert nc1 > 500  # the bed has formed: hundreds of contacts
    assert nc1 == nc2
    assert ke2 == pytest.approx(ke1, rel=1e-9)


def test_slab_balancing_keeps_the_bed_identical_to_one_rank(tmp_path):
    # The same bed with the beads only in the left half (x < 14.3 mm of 28.6 mm, periodic in x)
    # on 2 ranks with fix balance/slab re-cutting every 200 steps (threshold 1.0: it moves at
    # every re-balancing): the cut goes to the beads' median, about a quarter of the box, and the
    # beads that cross it change rank while in contact. Moving sub-domains must not change the
    # physics: same contact count and kinetic energy as one rank (where the fix does nothing),
    # to the tolerance argued in the test above.
    res, outs = [], []
    for n in (1, 2):
        outs.append(
            run_scene(
                "bed.in",
                {
                    "model": 1,
                    "nsettle": BED_SETTLE,
                    "nrun": BED_RUN,
                    "fillx": 0.0143,
                    "balance": 1,
                    "out": f"bal{n}.txt",
                },
                tmp_path,
                nprocs=n,
            )
        )
        res.append(load(tmp_path / f"bal{n}.txt")[0])
    (step1, nc1, ke1), (step2, nc2, ke2) = res
    assert step1 == step2 == BED_SETTLE + BED_RUN
    assert nc1 > 250
    assert nc1 == nc2
    assert ke2 == pytest.approx(ke1, rel=1e-9)
    assert "balance/slab" not in outs[0]  # one rank: nothing to balance
    cuts = [float(c) for c in re.findall(r"first cut at (\S+) m", outs[1])]
    assert cuts and 0.004 < cuts[-1] < 0.0105  # near the median 7.2 mm, far from 14.3 mm


def test_small_static_pile_does_not_creep_over_a_million_steps(tmp_path):
    m = sphere_mass(D)
    dt = math.pi * math.sqrt(m / KN_PLANE) / 50
    run_scene(
        "pile.in", {"dt": dt, "nsettle": 200000, "nrun": 1000000, "out": "pile.txt"}, tmp_path
    )
    p = load(tmp_path / "pile.txt")
    before, after = p[:4], p[4:]
    assert before[3, 2] > before[0, 2] + 1.5 * D / 2  # the top sphere still rests on the base
    assert np.max(np.abs(after - before)) < 1e-9
