"""Command-line contract and analytic limits of the standalone evaluator build/liquid-bridge."""

from __future__ import annotations

import math

import pytest
from liquid_bridge_eval import evaluator_path, lian_rupture, run_evaluator


@pytest.fixture(autouse=True)
def _evaluator_built():
    """Fail (never skip) when the evaluator is missing: build it (make build) or set
    LIQUID_BRIDGE_BIN."""
    assert evaluator_path().exists(), (
        f"evaluator {evaluator_path()} not built (make build, or LIQUID_BRIDGE_BIN)"
    )


KEYS = {"beta1", "beta2", "rho1", "rho2", "F_static", "F_viscous", "d_rupture"}


def test_output_keys_and_rupture_distance():
    out = run_evaluator(1e-3, 2e-3, 1e-5, 20.0, 1e-11, 0.072)
    assert set(out) >= KEYS
    assert out["d_rupture"] == pytest.approx(lian_rupture(20.0, 1e-11), rel=1e-12)
    assert out["F_static"] > 0.0


def test_plane_small_volume_limit():
    """Sphere-plane: F -> 4 pi gamma r cos(theta) for V -> 0 at contact."""
    out = run_evaluator(1e-3, math.inf, 0.0, 30.0, 1e-19, 0.072)
    assert out["beta2"] == 0.0
    assert out["F_static"] == pytest.approx(
        4 * math.pi * 0.072 * 1e-3 * math.cos(math.radians(30)), rel=3e-3
    )


def test_zero_beyond_rupture():
    d_r = lian_rupture(40.0, 1e-11)
    out = run_evaluator(1e-3, 1e-3, d_r * 1.001, 40.0, 1e-11, 0.072, mu=0.1, vn=0.1)
    assert out["F_static"] == 0.0 and out["F_viscous"] == 0.0
    inside = run_evaluator(1e-3, 1e-3, d_r * 0.999, 40.0, 1e-11, 0.072)
    assert inside["F_static"] > 0.0


def test_viscous_term_sign_clamp_and_lubrication_limit():
    r1, r2, mu, vn = 1e-3, 2e-3, 0.1, 0.01
    r_star = r1 * r2 / (r1 + r2)
    base = {"r1": r1, "r2": r2, "theta_deg": 20.0, "volume": 1e-10, "gamma": 0.072, "mu": mu}
    sep = run_evaluator(gap=1e-8, vn=vn, dmin=1e-9, **base)
    app = run_evaluator(gap=1e-8, vn=-vn, dmin=1e-9, **base)
    assert sep["F_viscous"] > 0.0 > app["F_viscous"]  # attractive positive when separating
    # rho2^2 >> d R*: Reynolds lubrication 6 pi mu R*^2 v_n / d
    assert sep["rho2"] ** 2 > 1e3 * 1e-8 * r_star
    assert sep["F_viscous"] == pytest.approx(6 * math.pi * mu * r_star**2 * vn / 1e-8, rel=1e-3)
    # clamp: at and below d_min the gap is d_min, so with a wide neck the force is the
    # lubrication limit at d_min, 6 pi mu R*^2 v_n / d_min, whatever the gap
    dmin = 1e-8
    lub = 6 * math.pi * mu * r_star**2 * vn / dmin
    for gap in (0.0, 1e-9, 5e-9, dmin):
        a = run_evaluator(gap=gap, vn=vn, dmin=dmin, **base)
        assert a["rho2"] ** 2 > 1e3 * dmin * r_star
        assert a["F_viscous"] == pytest.approx(lub, rel=2e-3), gap
    # above d_min the unclamped gap is used: smaller force at larger gap
    b = run_evaluator(gap=2e-8, vn=vn, dmin=dmin, **base)
    assert 0.0 < b["F_viscous"] < 0.6 * lub


def test_implicit_viscous_force_and_dashpot_number():
    """c_lubrication = 6 pi mu R*^2/d_min, dashpot_number = c_lubrication dt/m*, and the model's
    implicit force F_viscous/(1 + n c dt/m*) with c = F_viscous/v_n (c_viscous)."""
    r1, r2, mu, vn, dmin, dt, meff = 1e-3, 2e-3, 0.1, 0.01, 1e-5, 1e-4, 9.3e-6
    r_star = r1 * r2 / (r1 + r2)
    base = {
        "r1": r1,
        "r2": r2,
        "theta_deg": 10.0,
        "volume": 1e-11,
        "gamma": 0.0209,
        "mu": mu,
        "vn": vn,
        "dmin": dmin,
    }
    for n in (1, 3):
        out = run_evaluator(gap=2e-6, dt=dt, meff=meff, bridges=n, **base)
        c_lub = 6 * math.pi * mu * r_star**2 / dmin
        assert out["c_lubrication"] == pytest.approx(c_lub, rel=1e-12)
        assert out["dashpot_number"] == pytest.approx(c_lub * dt / meff, rel=1e-12)
        c = out["c_viscous"]
        assert c == pytest.approx(out["F_viscous"] / vn, rel=1e-12) and 0.0 < c <= c_lub
        assert out["F_viscous_implicit"] == pytest.approx(
            c * vn / (1 + n * c * dt / meff), rel=1e-12
        )
    plain = run_evaluator(gap=2e-6, **base)
    assert "F_viscous_implicit" not in plain and "dashpot_number" not in plain


@pytest.mark.parametrize(
    "args, name",
    [
        (["--r1", "-1"], "--r1"),
        (["--r2", "0"], "--r2"),
        (["--gap", "-1e-6"], "--gap"),
        (["--theta-deg", "90"], "--theta-deg"),
        (["--theta-deg", "-5"], "--theta-deg"),
        (["--volume", "0"], "--volume"),
        (["--gamma", "-0.1"], "--gamma"),
        (["--mu", "-1"], "--mu"),
        (["--dmin", "0"], "--dmin"),
        (["--dt", "1e-4"], "--meff"),
        (["--meff", "1e-5"], "--dt"),
        (["--dt", "0", "--meff", "1e-5"], "--dt"),
        (["--dt", "1e-4", "--meff", "1e-5", "--bridges", "0"], "--bridges"),
        (["--r1", "abc"], "--r1"),
        (["--bogus", "1"], "--bogus"),
    ],
)
def test_bad_arguments_fail_naming_the_argument(args, name):
    import subprocess

    good = {
        "--r1": "1e-3",
        "--r2": "1e-3",
        "--gap": "0",
        "--theta-deg": "0",
        "--volume": "1e-11",
        "--gamma": "0.072",
    }
    cmd = [str(evaluator_path())]
    for k, v in good.items():
        if k not in args:
            cmd += [k, v]
    cmd += args
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert proc.returncode != 0
    assert name in proc.stderr


def _cli(*args: str):
    import subprocess

    return subprocess.run(
        [str(evaluator_path()), *args], capture_output=True, text=True, check=False
    )


GOOD = ["--r2", "1e-3", "--gap", "1e-5", "--theta-deg", "10", "--gamma", "0.0209"]


def test_invalid_bridge_prints_no_force_and_fails():
    """V = 1e-6 m^3 between 1 mm spheres (V/R^3 = 1000) is far beyond the pendular range."""
    proc = _cli("--r1", "1e-3", "--volume", "1e-6", *GOOD)
    assert proc.returncode == 3
    import json

    out = json.loads(proc.stdout)
    assert out["status"] == "volume_too_large"
    assert out["F_static"] is None and out["F_viscous"] is None
    assert "no force printed" in proc.stderr


def test_equals_form_is_the_same_as_the_separate_value():
    a = _cli("--r1=1e-3", "--volume=1e-11", *GOOD)
    b = _cli("--r1", "1e-3", "--volume", "1e-11", *GOOD)
    assert a.returncode == b.returncode == 0 and a.stdout == b.stdout


def test_repeated_option_is_refused():
    proc = _cli("--r1", "1e-3", "--r1", "2e-3", "--volume", "1e-11", *GOOD)
    assert proc.returncode == 2 and "--r1: given more than once" in proc.stderr
    assert proc.stdout == ""
