"""Helpers for the drumpost tests: synthetic beds and dump files with known answers."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import numpy as np

from drumpost.writers import write_text_dump

R_DRUM = 0.25  # m, the paper's drum
THICK = 0.015  # m
PARTICLE_COLS = ["id", "type", "radius", "x", "y", "z", "vx", "vy", "vz"]


def bed_points(
    n: int,
    rng: np.random.Generator,
    fill: float = 0.4,
    radius: float = R_DRUM,
    margin: float = 0.003,
) -> np.ndarray:
    """n points uniformly distributed in the bottom circular segment holding ``fill`` of the disc
    (flat free surface), y uniform over the thickness; (n, 3) in m."""
    # chord height h below the centre: segment area fraction = (t - sin t) / (2 pi), t = 2 acos(h/R)
    ts = np.linspace(0, 2 * np.pi, 200001)
    t = ts[np.argmin(np.abs((ts - np.sin(ts)) / (2 * np.pi) - fill))]
    h = radius * np.cos(t / 2)  # distance of the chord below the centre (z = -h)
    out = np.empty((0, 3))
    r_in = radius - margin
    while out.shape[0] < n:
        m = 4 * n
        x = rng.uniform(-r_in, r_in, m)
        z = rng.uniform(-r_in, -h, m)
        ok = x * x + z * z < r_in * r_in
        y = rng.uniform(-THICK / 2 + margin, THICK / 2 - margin, m)
        out = np.vstack([out, np.column_stack([x, y, z])[ok]])
    return out[:n]


def particle_table(pos: np.ndarray, radius: np.ndarray, types: np.ndarray) -> np.ndarray:
    n = pos.shape[0]
    return np.column_stack([np.arange(1, n + 1), types, radius, pos, np.zeros((n, 3))])


def separated_bed(n_large: int, n_small: int, rng: np.random.Generator):
    """The paper's initial state: large (type 1, r = 2 mm) at x > 0, small (type 2, 1 mm) x < 0."""
    left = bed_points(4 * n_small, rng)
    left = left[left[:, 0] < 0][:n_small]
    right = bed_points(4 * n_large, rng)
    right = right[right[:, 0] > 0][:n_large]
    pos = np.vstack([right, left])
    radius = np.concatenate([np.full(n_large, 0.002), np.full(n_small, 0.001)])
    types = np.concatenate([np.ones(n_large, int), np.full(n_small, 2)])
    return pos, radius, types


def write_particles(path: Path, frames, gz: bool = False) -> Path:
    """frames: list of (step, pos, radius, types[, extra_cols dict])."""
    out = []
    for fr in frames:
        step, pos, radius, types = fr[:4]
        table = particle_table(pos, radius, types)
        cols = list(PARTICLE_COLS)
        if len(fr) > 4 and fr[4]:
            for name, col in fr[4].items():
                cols.append(name)
                table = np.column_stack([table, col])
        out.append({"step": step, "columns": cols, "data": table})
    return write_text_dump(path, out)


def mixed_types(n: int, p: float, rng: np.random.Generator) -> np.ndarray:
    return np.where(rng.random(n) < p, 1, 2)


def mix_fraction(
    pos: np.ndarray, f_large: float, rng: np.random.Generator, n_large: Optional[int] = None
):
    """Random species labels with the volume ratio of the paper; returns radius, types."""
    n = pos.shape[0]
    is_large = (
        rng.random(n) < f_large
        if n_large is None
        else np.isin(np.arange(n), rng.choice(n, n_large, replace=False))
    )
    return np.where(is_large, 0.002, 0.001), np.where(is_large, 1, 2)
