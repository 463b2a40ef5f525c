"""Toroidal liquid-bridge force (build/liquid-bridge) against the exact Young-Laplace bridge.

The bound asserted here is the one the error table in docs/liquid-bridge.md shows for the
small-bridge range V/R^3 <= 1e-2, d <= D_rupt/2 over r2/r1 in {1, 2, 5, plane} and
theta in {0, 20, 40, 60} deg: the largest |F_toroidal/F_exact - 1| there is 6.12 %.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import young_laplace
from liquid_bridge_eval import compare_row, evaluator_path, reduced_radius, run_evaluator

SMALL_BRIDGE_BOUND = 0.062  # table maximum 6.12 % (docs/liquid-bridge.md), rounded up to 0.1 %


@pytest.fixture(autouse=True)
def _evaluator_built():
    """Fail (never skip) when the evaluator is missing: build it (make build) or set
    LIQUID_BRIDGE_BIN."""
    assert evaluator_path().exists(), (
        f"evaluator {evaluator_path()} not built (make build, or LIQUID_BRIDGE_BIN)"
    )


@pytest.mark.parametrize("ratio", [1.0, 2.0, 5.0, math.inf])
@pytest.mark.parametrize("theta_deg", [0.0, 20.0, 40.0, 60.0])
def test_toroidal_force_within_table_bound_for_small_bridges(ratio, theta_deg):
    for v_over_r3 in (1e-4, 1e-2):
        row = compare_row(ratio, theta_deg, v_over_r3, np.array([0.0, 0.25, 0.5]))
        for c in row:
            assert not math.isnan(c.f_exact), f"no exact bridge at {c}"
            assert abs(c.rel_error) <= SMALL_BRIDGE_BOUND, c


@pytest.mark.parametrize("ratio", [1.0, 5.0, math.inf])
def test_reference_solver_reproduces_the_small_volume_limit(ratio):
    """The exact solver itself: F -> 2 pi gamma R cos(theta) at contact as V -> 0."""
    r1, gamma, theta = 1e-3, 0.072, math.radians(30.0)
    r2 = ratio * r1
    R = reduced_radius(r1, r2)
    limit = 2.0 * math.pi * gamma * R * math.cos(theta)
    errors = []
    for v_over_r3 in (1e-5, 1e-7, 1e-9):
        volume = v_over_r3 * R**3
        guess = run_evaluator(r1, r2, 0.0, 30.0, volume, gamma)
        sol = young_laplace.solve(
            r1,
            r2,
            0.0,
            theta,
            volume,
            gamma,
            guess["beta1"],
            1.0 / guess["rho2"] - 1.0 / guess["rho1"],
        )
        assert sol.force_spread < 1e-7  # F is constant along a constant-mean-curvature meridian
        errors.append(abs(sol.force / limit - 1.0))
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 3e-3


def test_large_wetting_bridge_force_rises_near_contact_in_both_models():
    """theta = 60 deg, V/R^3 = 0.1: positive Laplace pressure at contact, so the force first rises
    with the gap. The exact solution does so too: 'monotonic in d' holds only for suction
    bridges."""
    row = compare_row(1.0, 60.0, 0.1, np.array([0.0, 0.05, 0.1]))
    exact = [c.f_exact for c in row]
    tor = [c.f_toroidal for c in row]
    assert exact[1] > exact[0] and exact[2] > exact[1]
    assert tor[1] > tor[0] and tor[2] > tor[1]
