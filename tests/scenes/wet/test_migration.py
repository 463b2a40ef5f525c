"""Liquid migration (cohesion liquid_bridge liquid_migration on) in LIGGGHTS scenes
(migration.in): films and bridge volumes against volumes computed by hand from the rules of
docs/liquid-bridge.md ("Liquid migration"), the liquid budget (films + bridges) on 1 and 2 MPI
ranks and across write_restart / read_restart, and the refusals of bad input.

Expected values come from the documented formulas only:
  film at insertion  V_f = c 4/3 pi r^3
  take at formation  t_a = V_f,a phi_ab,  phi_ab = 1/2 (1 - sqrt(1 - (r_b/(r_a + r_b))^2))
                     (one bridge per particle and step here, so the demand is <= 1; wall: 1/2)
  rupture            g_a = V r_a^p / (r_a^p + r_b^p)   (wall: all to the particle)
"""

from __future__ import annotations

import math
import subprocess
from pathlib import Path

import pytest
from benchkit.liggghts import liggghts_binary, mpi_env

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[2]


SCENE = HERE / "migration.in"

C = 0.03
R1, R2 = 1e-3, 2e-3
THETA = 20.0
V_OUT = 0.05
N_OUT, N_IN, N_REST = 10000, 10020, 100
REL = 1e-12  # relative tolerance of volumes and of the budget


def vp(r: float) -> float:
    return 4.0 / 3.0 * math.pi * r**3


def phi(ra: float, rb: float | None) -> float:
    """Shi & McCarthy fraction of a's film that sees b (rb None: a plane)."""
    if rb is None:
        return 0.5
    q = rb / (ra + rb)
    return 0.5 * (1.0 - math.sqrt(1.0 - q * q))


def split(v: float, ra: float, rb: float, p: float) -> tuple[float, float]:
    wa, wb = ra**p, rb**p
    return v * wa / (wa + wb), v * wb / (wa + wb)


def base_vars(**kw):
    v = {
        "n": 2,
        "r1": R1,
        "r2": R2,
        "r3": R1,
        "content": C,
        "split": 3,
        "theta_deg": THETA,
        "gamma": 0.072,
        "mu": 0.0,
        "dmin": 1e-5,
        "v_out": V_OUT,
        "v_in": -V_OUT,
        "n_out": N_OUT,
        "n_in": N_IN,
        "n_rest": N_REST,
        "dt": 1e-6,
        "every": 500,
        "x0": 0.0,
        "procs": '"1 1 1"',
        "wall": 0,
        "wall_migration": "on",
        "from_restart": 0,
        "save": 0,
        "restart_in": "none",
        "restart_out": "none",
        "migrate": 1,
        "skin": 5e-4,
        "extra_settings": '""',
        "set_film": 0,
        "film_value": 0.0,
        "v_drift": 0.0,
        "unfix_wall": 0,
    }
    v.update(kw)
    return v


def run_scene(workdir: Path, variables: dict, np: int = 1, expect_error: bool = False) -> str:
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = [str(liggghts_binary()), "-echo", "none", "-log", "none", "-in", str(SCENE)]
    for k, v in variables.items():
        cmd += ["-var", k, *([v.strip('"')] if isinstance(v, str) else [str(v)])]
    if np > 1:
        cmd = ["mpirun", "-np", str(np)] + cmd
    proc = subprocess.run(
        cmd, cwd=workdir, capture_output=True, timeout=600, env=mpi_env(), check=False
    )
    out = (proc.stdout + proc.stderr).decode("utf-8", errors="replace")
    if expect_error:
        assert proc.returncode != 0 or "ERROR" in out, out[-2000:]
        assert "ERROR" in out, out[-2000:]
    else:
        assert proc.returncode == 0 and "RESULT done=1" in out, out[-3000:]
    return out


def read_films(path: Path) -> dict[int, dict[int, tuple[float, float]]]:
    """step -> {id: (liquidFilm, liquidInBridges)}."""
    out: dict[int, dict[int, tuple[float, float]]] = {}
    lines = path.read_text().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[k + 1]), int(lines[k + 3])
            rows = [lines[k + 9 + m].split() for m in range(n)]
            out[step] = {int(r[0]): (float(r[1]), float(r[2])) for r in rows}
            k += 9 + n
        else:
            k += 1
    return out


def read_budget(path: Path) -> list[tuple[int, float, float, float]]:
    return [
        (int(a), float(b), float(c), float(d))
        for a, b, c, d in (ln.split() for ln in path.read_text().splitlines() if ln.strip())
    ]


def assert_budget(path: Path, expected_total: float, min_rows: int = 5):
    rows = read_budget(path)
    assert len(rows) >= min_rows
    for step, films, inbr, total in rows:
        assert total == pytest.approx(expected_total, rel=REL, abs=0.0), step
        assert films + inbr == pytest.approx(total, rel=1e-15)


def pair_story(r1: float, r2: float, p: float):
    """Films of a pair of fresh particles: after formation, after rupture, after re-formation."""
    f1, f2 = C * vp(r1), C * vp(r2)
    t1, t2 = f1 * phi(r1, r2), f2 * phi(r2, r1)
    v = t1 + t2
    formed = (f1 - t1, f2 - t2, v)
    g1, g2 = split(v, r1, r2, p)
    broken = (formed[0] + g1, formed[1] + g2)
    s1, s2 = broken[0] * phi(r1, r2), broken[1] * phi(r2, r1)
    reformed = (broken[0] - s1, broken[1] - s2, s1 + s2)
    return formed, broken, reformed


def check_pair_story(films, r1, r2, p):
    formed, broken, reformed = pair_story(r1, r2, p)
    steps = sorted(films)
    first, last = films[steps[0]], films[steps[-1]]
    # step 0: the bridge formed in the setup pass
    assert first[1][0] == pytest.approx(formed[0], rel=REL)
    assert first[2][0] == pytest.approx(formed[1], rel=REL)
    assert first[1][1] == pytest.approx(formed[2] / 2, rel=REL)
    assert first[2][1] == pytest.approx(formed[2] / 2, rel=REL)
    # apart: rupture happened (no liquid in bridges) at some output before the return
    apart = [s for s in steps if films[s][1][1] == 0.0 and films[s][2][1] == 0.0]
    assert apart, "the bridge never ruptured"
    for s in apart:
        assert films[s][1][0] == pytest.approx(broken[0], rel=REL)
        assert films[s][2][0] == pytest.approx(broken[1], rel=REL)
    # back in contact: re-formed from the new films
    assert last[1][0] == pytest.approx(reformed[0], rel=REL)
    assert last[2][0] == pytest.approx(reformed[1], rel=REL)
    assert last[1][1] + last[2][1] == pytest.approx(reformed[2], rel=REL)


@pytest.mark.parametrize("p", [3, 0])
def test_pair_form_rupture_reform_against_hand_volumes(tmp_path, p):
    run_scene(tmp_path, base_vars(split=p))
    films = read_films(tmp_path / "films.dump")
    check_pair_story(films, R1, R2, p)
    assert_budget(tmp_path / "budget.txt", C * (vp(R1) + vp(R2)))


def test_bridge_volume_in_history_is_the_sum_of_the_takes(tmp_path):
    run_scene(tmp_path, base_vars())
    formed, _, _ = pair_story(R1, R2, 3)
    rows = (tmp_path / "pairs.dump").read_text().splitlines()
    k = rows.index("ITEM: TIMESTEP")
    n = int(rows[k + 3])
    assert n >= 1
    entry = rows[k + 9].split()  # id i, id j, periodic, lb_state, lb_beta, lb_slope, lb_volume
    assert float(entry[3]) == 1.0
    assert float(entry[6]) == pytest.approx(formed[2], rel=REL)
    d_rupt = (1.0 + 0.5 * math.radians(THETA)) * formed[2] ** (1.0 / 3.0)  # Lian et al. 1993
    assert float(entry[7]) == pytest.approx(d_rupt, rel=REL)


def test_a_large_film_fills_the_bridge_up_to_the_pendular_limit(tmp_path):
    """Particle 1's film set to 1e-8 m^3 (set property/atom): the takes exceed V_max, the
    static rule's volume at c = 0.2; both are scaled by V_max / (t_1 + t_2), the rest stays."""
    f1, f2 = 1e-8, C * vp(R2)
    run_scene(tmp_path, base_vars(set_film=1, film_value=f1, n_out=10, n_in=0, n_rest=0, every=5))
    t1, t2 = f1 * phi(R1, R2), f2 * phi(R2, R1)
    vmax = 0.2 * (vp(R1) * phi(R1, R2) + vp(R2) * phi(R2, R1))
    assert t1 + t2 > vmax
    s1, s2 = t1 * vmax / (t1 + t2), t2 * vmax / (t1 + t2)
    first = read_films(tmp_path / "films.dump")[0]
    assert first[1] == pytest.approx((f1 - s1, vmax / 2), rel=REL)
    assert first[2] == pytest.approx((f2 - s2, vmax / 2), rel=REL)
    assert_budget(tmp_path / "budget.txt", f1 + f2, min_rows=1)


def test_three_particles_share_and_reform(tmp_path):
    """1 - 2 - 3 on a line, 2 the small middle one: both bridges form at step 0 from particle 2's
    film (demand 2 phi < 1); 3 leaves (its bridge ruptures) and comes back (re-forms)."""
    r1, r2, r3 = 1e-3, 0.5e-3, 1.5e-3
    run_scene(tmp_path, base_vars(n=3, r1=r1, r2=r2, r3=r3, n_out=14000, n_in=14020))
    films = read_films(tmp_path / "films.dump")
    f1, f2, f3 = C * vp(r1), C * vp(r2), C * vp(r3)
    assert phi(r2, r1) + phi(r2, r3) < 1.0
    t12, t21 = f1 * phi(r1, r2), f2 * phi(r2, r1)
    t23, t32 = f2 * phi(r2, r3), f3 * phi(r3, r2)
    v12, v23 = t12 + t21, t23 + t32
    first = films[0]
    assert first[1] == pytest.approx((f1 - t12, v12 / 2), rel=REL)
    assert first[2] == pytest.approx((f2 - t21 - t23, v12 / 2 + v23 / 2), rel=REL)
    assert first[3] == pytest.approx((f3 - t32, v23 / 2), rel=REL)
    g2, g3 = split(v23, r2, r3, 3)
    b2, b3 = f2 - t21 - t23 + g2, f3 - t32 + g3
    apart = [s for s in films if films[s][3][1] == 0.0]
    assert apart
    for s in apart:
        assert films[s][2] == pytest.approx((b2, v12 / 2), rel=REL)
        assert films[s][3][0] == pytest.approx(b3, rel=REL)
    s23, s32 = b2 * phi(r2, r3), b3 * phi(r3, r2)
    last = films[max(films)]
    assert last[1] == pytest.approx((f1 - t12, v12 / 2), rel=REL)  # the 1-2 bridge stays
    assert last[2] == pytest.approx((b2 - s23, v12 / 2 + (s23 + s32) / 2), rel=REL)
    assert last[3] == pytest.approx((b3 - s32, (s23 + s32) / 2), rel=REL)
    assert_budget(tmp_path / "budget.txt", f1 + f2 + f3)


def test_wall_takes_half_of_what_is_left_and_gives_all_back(tmp_path):
    """Particle 1 touches a plane and particle 2 at step 0: the pair bridge forms first (pair
    pass), then the wall bridge takes phi = 1/2 of what is left."""
    run_scene(tmp_path, base_vars(wall=1))
    films = read_films(tmp_path / "films.dump")
    f1, f2 = C * vp(R1), C * vp(R2)
    t1, t2 = f1 * phi(R1, R2), f2 * phi(R2, R1)
    vw = 0.5 * (f1 - t1)
    first = films[0]
    assert first[1] == pytest.approx((f1 - t1 - vw, (t1 + t2) / 2 + vw), rel=REL)
    assert first[2] == pytest.approx((f2 - t2, (t1 + t2) / 2), rel=REL)
    assert_budget(tmp_path / "budget.txt", f1 + f2)


def test_a_removed_wall_gives_its_bridges_back(tmp_path):
    """The wall of the previous scene is unfixed after 10 steps (the pair bridge stays): its
    bridge is no longer seen and its liquid goes back to particle 1's film (the ledger)."""
    run_scene(tmp_path, base_vars(wall=1, n_out=10, n_in=0, n_rest=100, every=10, unfix_wall=1))
    films = read_films(tmp_path / "films.dump")
    f1, f2 = C * vp(R1), C * vp(R2)
    t1, t2 = f1 * phi(R1, R2), f2 * phi(R2, R1)
    last = films[max(films)]
    assert last[1] == pytest.approx((f1 - t1, (t1 + t2) / 2), rel=REL)
    assert last[2] == pytest.approx((f2 - t2, (t1 + t2) / 2), rel=REL)
    assert_budget(tmp_path / "budget.txt", f1 + f2)


@pytest.mark.parametrize(
    "x0,v_drift",
    [(-2.5e-3, 0.0), (-1.5e-3, 0.5)],
    ids=["across-boundary", "crossing-while-bridged"],
)
def test_two_ranks_pair_across_the_boundary(tmp_path, x0, v_drift):
    """processors 2 1 1 cut the box at x = 0: the pair forms, ruptures and re-forms across the
    cut (or drifts across it while bridged); films and budget as on one rank and by hand."""
    v = base_vars(x0=x0, v_drift=v_drift, procs='"2 1 1"')
    run_scene(tmp_path / "np2", v, np=2)
    films2 = read_films(tmp_path / "np2" / "films.dump")
    check_pair_story(films2, R1, R2, 3)
    assert_budget(tmp_path / "np2" / "budget.txt", C * (vp(R1) + vp(R2)))
    v["procs"] = '"1 1 1"'
    run_scene(tmp_path / "np1", v)
    films1 = read_films(tmp_path / "np1" / "films.dump")
    assert sorted(films1) == sorted(films2)
    for s in films1:
        for i in (1, 2):
            assert films1[s][i] == pytest.approx(films2[s][i], rel=1e-14)


@pytest.mark.parametrize("np", [1, 2])
def test_restart_keeps_films_and_bridge(tmp_path, np):
    """Stop while the pair is bridged (write_restart), resume from the file and pull apart: the
    rupture returns the volume formed before the restart; the budget is that of the first run."""
    procs = '"2 1 1"' if np == 2 else '"1 1 1"'
    x0 = -2.5e-3 if np == 2 else 0.0
    first = tmp_path / "first"
    run_scene(
        first,
        base_vars(
            n_out=3000,
            n_in=0,
            n_rest=0,
            save=1,
            restart_out="bridged.restart",
            procs=procs,
            x0=x0,
        ),
        np=np,
    )
    second = tmp_path / "second"
    run_scene(
        second,
        base_vars(
            from_restart=1,
            restart_in=str(first / "bridged.restart"),
            n_rest=9000,
            procs=procs,
            x0=x0,
        ),
        np=np,
    )
    formed, broken, _ = pair_story(R1, R2, 3)
    films = read_films(second / "films.dump")
    s0 = min(films)
    assert s0 == 3000
    assert films[s0][1] == pytest.approx((formed[0], formed[2] / 2), rel=REL)
    last = films[max(films)]
    assert last[1] == pytest.approx((broken[0], 0.0), rel=REL, abs=0.0)
    assert last[2] == pytest.approx((broken[1], 0.0), rel=REL, abs=0.0)
    total = C * (vp(R1) + vp(R2))
    assert_budget(first / "budget.txt", total)
    assert_budget(second / "budget.txt", total)


def test_restart_without_migration_is_refused(tmp_path):
    run_scene(
        tmp_path,
        base_vars(migrate=0, n_out=100, n_in=0, n_rest=0, save=1, restart_out="s.restart"),
    )
    out = run_scene(
        tmp_path / "b",
        base_vars(from_restart=1, restart_in=str(tmp_path / "s.restart")),
        expect_error=True,
    )
    assert "restart file has no liquidFilm" in out


@pytest.mark.parametrize(
    "kw,message",
    [
        ({"extra_settings": '"volume_fixed on"'}, "volume_fixed must be off (got on)"),
        (
            {"split": 2},
            "liquidRuptureSplit (fix property/global, exponent p of the rupture split",
        ),
        (
            {"set_film": 1, "film_value": -1e-12},
            "must be >= 0, got -1e-12 for atom 1 of type 1",
        ),
        (
            {"wall": 1, "wall_migration": "off"},
            "set liquid_migration on for fix wall/gran too",
        ),
    ],
    ids=["volume_fixed", "split", "negative-film", "wall-mismatch"],
)
def test_bad_input_is_refused(tmp_path, kw, message):
    out = run_scene(tmp_path, base_vars(n_out=10, n_in=0, n_rest=0, **kw), expect_error=True)
    line = next((ln for ln in out.splitlines() if "ERROR" in ln), "")
    assert message in line, out[-1500:]
