"""The fill-fraction measurement of drum_outputs on a synthetic bed with a known surface:
a simple-cubic lattice of 2 mm spheres (spacing 2 mm) inside the 40 mm drum up to a flat top.
Its bed is everything below the lattice top z_top = z_c + r, so the fill fraction must equal
the circular-segment area below z_top over pi R^2."""

from __future__ import annotations

import math

import drum_outputs as do
import numpy as np
import pytest


def segment_area(radius: float, z: float) -> float:
    """Area of the part of a circle of `radius` (centre 0) below height z."""
    return radius**2 * math.acos(-z / radius) + z * math.sqrt(radius**2 - z**2)


@pytest.mark.parametrize("z_c", [-0.012, -0.006, -0.002, 0.004])
def test_fill_of_lattice_bed(z_c):
    R, r, a = 0.02, 0.001, 0.002
    g = np.arange(-R, R + 1e-12, a)
    ys = np.arange(-0.006, 0.0061, a)
    X, Y, Z = np.meshgrid(g, ys, g, indexing="ij")
    keep = ((R - r) ** 2 >= X**2 + Z**2) & (z_c + 1e-12 >= Z)
    pos = np.column_stack((X[keep], Y[keep], Z[keep]))
    n = len(pos)
    data = np.column_stack((np.arange(1, n + 1), np.ones(n), np.full(n, r), pos))
    frame = do.Frame(0, ["id", "type", "radius", "x", "y", "z"], data)
    z_top = z_c + r
    expected = segment_area(R, z_top) / (math.pi * R**2)
    assert do.fill_fraction(frame, R) == pytest.approx(expected, abs=0.01)
