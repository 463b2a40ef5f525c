"""meshes/make_drum_mesh.py and the committed drum STLs: closed surface, exact end plates,
faceting error within the stated 1 % of a small particle's radius, committed files up to date."""

from __future__ import annotations

import importlib.util
import math
import sys
from collections import Counter

import drum_outputs as do
import numpy as np
import pytest

_spec = importlib.util.spec_from_file_location("make_drum_mesh", do.MESHES / "make_drum_mesh.py")
mdm = importlib.util.module_from_spec(_spec)
sys.modules["make_drum_mesh"] = mdm
_spec.loader.exec_module(mdm)

R_SMALL = 0.5 * do.D_SMALL
COMMITTED = {0.5: "drum_D500_L15.stl", 0.06: "drum_D60_L15.stl", 0.04: "drum_D40_L15.stl"}


def read_binary_stl(path) -> np.ndarray:
    raw = path.read_bytes()
    n = int.from_bytes(raw[80:84], "little")
    rec = np.frombuffer(
        raw[84 : 84 + 50 * n], dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]
    )
    return rec["v"].astype(float)


def edges_shared_twice(tri: np.ndarray) -> bool:
    pts = np.round(tri.reshape(-1, 3), 9)
    _, inv = np.unique(pts, axis=0, return_inverse=True)
    faces = inv.reshape(-1, 3)
    count = Counter()
    for a, b, c in faces:
        for e in ((a, b), (b, c), (c, a)):
            count[tuple(sorted(e))] += 1
    return set(count.values()) == {2}


@pytest.mark.parametrize("diameter", [0.5, 0.1, 0.04])
def test_generated_drum_geometry(diameter):
    spec = mdm.DrumSpec(diameter, do.THICKNESS)
    tri, n = mdm.drum_triangles(spec)
    R = 0.5 * diameter
    # faceting error: sagitta of the inscribed N-gon, R (1 - cos(pi/N)) <= 1 % r_small,
    # and N is the smallest multiple of 4 that achieves it
    assert R * (1 - math.cos(math.pi / n)) <= 0.01 * R_SMALL
    assert R * (1 - math.cos(math.pi / (n - 4))) > 0.01 * R_SMALL
    assert n % 4 == 0
    assert edges_shared_twice(tri), "surface not closed"
    v = tri.reshape(-1, 3)
    rho = np.hypot(v[:, 0], v[:, 2])
    assert rho.max() == pytest.approx(R, rel=1e-12)
    on_plate = np.isclose(np.abs(v[:, 1]), 0.5 * do.THICKNESS, rtol=0, atol=1e-15)
    assert np.all(on_plate | np.isclose(rho, R, rtol=1e-12))
    # enclosed volume (divergence theorem) = N-gon area x L; normals point inwards
    vol = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6.0
    polygon = 0.5 * n * R**2 * math.sin(2 * math.pi / n)
    assert -vol == pytest.approx(polygon * do.THICKNESS, rel=1e-9)
    # no degenerate facet (LIGGGHTS' soft limit: smallest angle > 0.5 degrees)
    a, b, c = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0], tri[:, 2] - tri[:, 1]

    def ang(u, w):
        cosang = np.einsum("ij,ij->i", u, w) / np.linalg.norm(u, axis=1) / np.linalg.norm(w, axis=1)
        return np.degrees(np.arccos(np.clip(cosang, -1, 1)))

    a0, a1 = ang(a, b), ang(-a, c)
    assert np.minimum(np.minimum(a0, a1), 180 - a0 - a1).min() > 0.5


@pytest.mark.parametrize("diameter,name", sorted(COMMITTED.items()))
def test_committed_stl_is_generator_output(diameter, name):
    path = do.MESHES / name
    committed = read_binary_stl(path)
    tri, _ = mdm.drum_triangles(mdm.DrumSpec(diameter, do.THICKNESS))
    np.testing.assert_allclose(committed, tri.astype(np.float32).astype(float), rtol=0, atol=0)


def test_bad_input_is_rejected():
    with pytest.raises(ValueError, match="diameter"):
        mdm.DrumSpec(-0.5, do.THICKNESS)
    with pytest.raises(ValueError, match="axial_segments"):
        mdm.DrumSpec(0.5, do.THICKNESS, axial_segments=0)
