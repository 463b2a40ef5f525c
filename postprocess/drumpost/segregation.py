"""Segregation index of Gao et al. (2011), Eq. (5)-(7).

    S = sqrt( (1/k) * sum_i k_i (a_i - a_bar)^2 )        (5)
    k = sum_i k_i                                          (6)
    k_i = N_i / N_t                                        (7)

Cells are squares of side ``cell`` (20 mm in the paper) in the drum cross-section, one cell through
the whole axial thickness. A particle belongs to the cell of its centre. N_i is the number of
"equivalent particles" in cell i (a particle of diameter d counts (d/d_small)^3), N_t = sum N_i,
a_i is the volume fraction of the tracked species in cell i (= its share of the equivalent
count) and a_bar its fraction in the whole drum. Empty cells have k_i = 0 and drop out.

The grid has a cell corner at ``origin`` (relative to the drum centre, default the centre itself),
so the vertical plane through the drum axis -- the paper's initial interface -- is a cell boundary.
With that grid the fully separated initial state gives exactly S = sqrt(a_bar (1 - a_bar)), which
is 0.5 for the paper's 1:1 volume ratio.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Tuple

import numpy as np

from .errors import OptionError
from .geometry import DrumGeometry
from .particles import ParticleFrame
from .species import SpeciesSpec

__all__ = [
    "CellStats",
    "cell_stats",
    "segregation_index",
    "segregation_of_frame",
    "random_mix_reference",
    "auto_cell",
]


@dataclass
class CellStats:
    """Per-occupied-cell sums; ``ix, iz`` are integer cell indices (cell = [ix, ix+1) * size)."""

    ix: np.ndarray
    iz: np.ndarray
    n_equiv: np.ndarray  # N_i
    n_tracked: np.ndarray  # equivalent count of the tracked species in cell i
    cell: float
    origin: Tuple[float, float]

    @property
    def a(self) -> np.ndarray:
        return self.n_tracked / self.n_equiv

    @property
    def a_bar(self) -> float:
        return float(self.n_tracked.sum() / self.n_equiv.sum())

    @property
    def k(self) -> np.ndarray:
        return self.n_equiv / self.n_equiv.sum()

    def index(self) -> float:
        k = self.k
        return float(np.sqrt(np.sum(k * (self.a - self.a_bar) ** 2) / np.sum(k)))


def cell_stats(
    xz: np.ndarray,
    weights: np.ndarray,
    tracked: np.ndarray,
    cell: float = 0.02,
    origin: Tuple[float, float] = (0.0, 0.0),
) -> CellStats:
    """Bin particles (cross-section coordinates ``xz``, (N, 2)) into square cells."""
    if not (cell > 0 and np.isfinite(cell)):
        raise OptionError(f"cell size must be a positive length in m, got {cell!r}")
    if xz.shape[0] == 0:
        raise OptionError("the segregation index needs at least one particle; the frame is empty")
    if not np.all(np.isfinite(xz)):
        raise OptionError("particle positions contain NaN or inf")
    ij = np.floor((xz - np.asarray(origin)) / cell).astype(np.int64)
    lo = ij.min(axis=0)
    ij -= lo
    nz = int(ij[:, 1].max()) + 1
    flat = ij[:, 0] * nz + ij[:, 1]
    size = int(flat.max()) + 1
    n_eq = np.bincount(flat, weights=weights, minlength=size)
    n_tr = np.bincount(flat, weights=np.where(tracked, weights, 0.0), minlength=size)
    occ = np.nonzero(n_eq > 0)[0]
    return CellStats(
        ix=occ // nz + lo[0],
        iz=occ % nz + lo[1],
        n_equiv=n_eq[occ],
        n_tracked=n_tr[occ],
        cell=cell,
        origin=origin,
    )


def segregation_index(
    xz: np.ndarray,
    weights: np.ndarray,
    tracked: np.ndarray,
    cell: float = 0.02,
    origin: Tuple[float, float] = (0.0, 0.0),
) -> float:
    """S of the paper's Eq. (5) for cross-section coordinates, equivalent counts and a species
    mask."""
    return cell_stats(xz, weights, tracked, cell, origin).index()


def segregation_of_frame(
    frame: ParticleFrame,
    species: SpeciesSpec = SpeciesSpec(),
    geometry: DrumGeometry = DrumGeometry(),
    cell: float = 0.02,
    origin: Tuple[float, float] = (0.0, 0.0),
) -> CellStats:
    """Cell statistics of one particle frame (call ``.index()`` for S)."""
    xz = geometry.project(frame.pos)
    return cell_stats(xz, species.weights(frame), species.tracked_mask(frame), cell, origin)


def random_mix_reference(
    frame: ParticleFrame,
    species: SpeciesSpec = SpeciesSpec(),
    geometry: DrumGeometry = DrumGeometry(),
    cell: float = 0.02,
    origin: Tuple[float, float] = (0.0, 0.0),
    samples: int = 20,
    seed: int = 0,
) -> Tuple[float, float]:
    """Mean and standard deviation of S when the particles' species (with their weights) are
    randomly permuted over the occupied positions: the value a perfectly random mix of this bed
    would show. S never reaches 0 with finite cells; compare plateaus with this floor.

    For equal-size particles E[S^2] = p(1-p)(M-1)/N exactly (M occupied cells, N particles,
    p the tracked fraction; tests/python/test_drumpost_segregation.py); with two sizes the
    value is estimated by sampling.
    """
    if samples < 2:
        raise OptionError(f"random-mix reference needs >= 2 samples, got {samples}")
    xz = geometry.project(frame.pos)
    w = species.weights(frame)
    tr = species.tracked_mask(frame)
    rng = np.random.default_rng(seed)
    vals = []
    for _ in range(samples):
        perm = rng.permutation(w.size)
        vals.append(cell_stats(xz, w[perm], tr[perm], cell, origin).index())
    return float(np.mean(vals)), float(np.std(vals, ddof=1))


def auto_cell(geometry: DrumGeometry, frame: ParticleFrame | None = None) -> float:
    """Cell side for ``--cell auto``: the paper's ratio, drum diameter / 25 (20 mm in 500 mm),
    but not below two diameters of the largest particle (the paper's cell is five), so that a
    small drum with the paper's particles still has cells holding several particles."""
    cell = 2.0 * geometry.radius / 25.0
    if frame is not None and frame.radius is not None and frame.n:
        cell = max(cell, 4.0 * float(frame.radius.max()))
    return cell
