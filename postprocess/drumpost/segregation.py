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
from typing import Optional, Tuple

import numpy as np

from .errors import OptionError
from .geometry import DrumGeometry
from .particles import ParticleFrame
from .species import SpeciesSpec

#: the paper's segregation cell side (m), 20 mm in its 500 mm drum (Gao et al. 2011, Eq. 5-7)
PAPER_CELL = 0.02
#: largest segregation grid (cells over the bed's bounding box) before refusing the cell size
MAX_GRID_CELLS = 1e8

__all__ = [
    "CellStats",
    "cell_stats",
    "segregation_index",
    "segregation_of_frame",
    "random_mix_reference",
    "auto_cell",
    "resolve_cell",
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
    span = np.ptp(xz, axis=0) / cell + 2
    if float(span[0]) * float(span[1]) > MAX_GRID_CELLS:
        raise OptionError(
            f"cell {cell:g} m gives a grid of about {span[0]:.3g} x {span[1]:.3g} cells over the "
            f"bed, more than {MAX_GRID_CELLS:.0e} (memory); the cell is a length in m"
        )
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


def resolve_cell(
    cell: Optional[float],
    geometry: DrumGeometry,
    frame: Optional[ParticleFrame],
    species: SpeciesSpec,
    default: bool = False,
) -> float:
    """The segregation cell of a run: ``cell`` (m) or, for None (``--cell auto``),
    :func:`auto_cell`; refused outside [d_small / 4, drum radius] (a cell larger than the
    radius leaves at most a few cells in the bed, one below a quarter of the small particles'
    diameter holds at most one particle: both are typically a length given in mm).
    ``default``: the cell is the default (:data:`PAPER_CELL`), not given by the user."""
    value = auto_cell(geometry, frame) if cell is None else cell
    d_small = species.d_small
    if d_small is None and frame is not None and frame.n:
        d_small = 2.0 * float(species.radii(frame).min())
    lo = d_small / 4 if d_small else 0.0
    if not lo <= value <= geometry.radius:
        low = (
            f"{lo:.3g} m (a quarter of the small diameter {d_small * 1e3:.3g} mm)"
            if d_small
            else "0 m"
        )
        what = (
            f"the default --cell {value:g} m (the paper's cell, for its 500 mm drum)"
            if default
            else f"--cell {value:g} m"
        )
        raise OptionError(
            f"{what} is outside the allowed range {low} to {geometry.radius:.3g} m "
            "(the drum radius); give --cell auto or a length in m in that range"
        )
    return value


def auto_cell(geometry: DrumGeometry, frame: ParticleFrame | None = None) -> float:
    """Cell side for ``--cell auto``: the paper's ratio, drum diameter / 25 (20 mm in 500 mm),
    but not below two diameters of the largest particle (the paper's cell is five), so that a
    small drum with the paper's particles still has cells holding several particles."""
    cell = 2.0 * geometry.radius / 25.0
    if frame is not None and frame.radius is not None and frame.n:
        cell = max(cell, 4.0 * float(frame.radius.max()))
    return cell
