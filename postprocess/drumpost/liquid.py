"""Where the liquid sits, with liquid migration on (docs/liquid-bridge.md, "Liquid migration").

Each particle holds its film V_f (dump column ``f_liquidFilm``) and V_b: half of each of its pair
bridges plus what it has lent to wall bridges (``f_liquidInBridges``), in m^3. The sum of V_f +
V_b over the particles is the run's whole liquid (the budget line of the cases). Per particle:

    film content  c_f = V_f / V_p,    held content  c_h = (V_f + V_b) / V_p,    V_p = 4/3 pi r^3

both to compare with the liquid content c_0 every particle starts with (run.params
``liquid_content``; with the static film c_h = c_0 for every particle at all times).

Cells: each species (small, large, both) in each radial ring of the drum's cross-section,
r / R in [k / n, (k + 1) / n) about the drum axis (ring ``all``: every particle). A cell's
contents are its liquid over its particles' volume, sum V_f / sum V_p and sum (V_f + V_b) /
sum V_p (the local moisture content; for the whole bed the held content is c_0 while no liquid
is lost); ``share`` is the part of the frame's whole liquid its particles hold. Over an ensemble
(one frame per member) each value is the mean over the members that have particles in the cell,
with the Student-t 95 % interval of that mean (drumpost.stats).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, List, Sequence

import numpy as np

from .errors import MissingColumnError, OptionError
from .geometry import DrumGeometry
from .particles import ParticleFrame
from .species import SpeciesSpec
from .stats import mean_se, t_quantile

__all__ = [
    "FILM",
    "BRIDGES",
    "VALUES",
    "LiquidFrame",
    "liquid_frame",
    "cell_rows",
    "ensemble_rows",
    "series_rows",
]

FILM = "f_liquidFilm"
BRIDGES = "f_liquidInBridges"
#: the per-cell values (mean over the cell's particles, share of the frame's whole liquid)
VALUES = ("film_content", "held_content", "share")
SPECIES = ("small", "large", "both")


@dataclass(frozen=True)
class LiquidFrame:
    """One frame's particles: ring index, large or not, film, liquid held and volume [m^3]."""

    step: int
    ring: np.ndarray
    large: np.ndarray
    film: np.ndarray
    held: np.ndarray
    volume: np.ndarray
    rings: int

    @property
    def held_content(self) -> np.ndarray:
        """c_h of every particle."""
        return self.held / self.volume


def liquid_frame(
    frame: ParticleFrame, species: SpeciesSpec, geometry: DrumGeometry, rings: int
) -> LiquidFrame:
    """The frame's liquid per particle (module docstring); an error naming the column when the
    dump has no films."""
    if rings < 1:
        raise OptionError(f"--rings must be >= 1, got {rings}")
    film, bridges = (_column(frame, name) for name in (FILM, BRIDGES))
    if np.any(film < 0) or np.any(bridges < 0):
        raise OptionError(f"{frame.source}: step {frame.step}: a negative {FILM} or {BRIDGES}")
    r = species.radii(frame)
    vp = 4.0 / 3.0 * math.pi * r**3
    rr = np.hypot(*geometry.project(frame.pos).T) / geometry.radius
    ring = np.minimum((rr * rings).astype(np.intp), rings - 1)
    return LiquidFrame(
        step=frame.step,
        ring=ring,
        large=species.is_large(frame),
        film=film,
        held=film + bridges,
        volume=vp,
        rings=rings,
    )


def _column(frame: ParticleFrame, name: str) -> np.ndarray:
    if name not in frame.extra:
        raise MissingColumnError(
            f"the liquid's distribution needs the column '{name}' (a run with -var "
            f"liquid_migration 1 -var dump_liquid 1), but the dump has only "
            f"[{' '.join(frame.columns)}]",
            frame.source,
            frame.header_line,
        )
    return frame.extra[name]


def _cells(lf: LiquidFrame):
    """(species, ring label, r_in / R, r_out / R, mask) of every cell."""
    n = lf.rings
    bounds = [(str(k), k / n, (k + 1) / n, lf.ring == k) for k in range(n)]
    bounds.append(("all", 0.0, 1.0, np.ones(lf.ring.size, dtype=bool)))
    for sp in SPECIES:
        pick = lf.large if sp == "large" else ~lf.large if sp == "small" else None
        for label, lo, hi, m in bounds:
            yield sp, label, lo, hi, (m if pick is None else m & pick)


def cell_rows(lf: LiquidFrame) -> List[Dict]:
    """One row per cell: particles and the VALUES (NaN means for an empty cell)."""
    total = float(lf.held.sum())
    rows = []
    for sp, label, lo, hi, m in _cells(lf):
        k = int(m.sum())
        rows.append(
            {
                "species": sp,
                "ring": label,
                "r_in/R": lo,
                "r_out/R": hi,
                "particles": k,
                "film_content": float(lf.film[m].sum() / lf.volume[m].sum()) if k else math.nan,
                "held_content": float(lf.held[m].sum() / lf.volume[m].sum()) if k else math.nan,
                "share": float(lf.held[m].sum()) / total if total > 0 else math.nan,
            }
        )
    return rows


def ensemble_rows(members: Sequence[List[Dict]]) -> List[Dict]:
    """Cell rows of several members (the same cells) -> mean over the members with particles in
    the cell, with the 95 % Student-t interval (NaN for fewer than two)."""
    if not members:
        raise OptionError("no members")
    out = []
    for cells in zip(*members):
        first = cells[0]
        row = {k: first[k] for k in ("species", "ring", "r_in/R", "r_out/R")}
        have = [c for c in cells if c["particles"] > 0]
        row["members"] = len(have)
        row["particles"] = float(np.mean([c["particles"] for c in cells]))
        for v in VALUES:
            mean, se = mean_se([c[v] for c in have])
            half = se * t_quantile(0.975, len(have) - 1) if len(have) > 1 else math.nan
            row[v] = mean
            row[f"{v}_low"] = mean - half
            row[f"{v}_high"] = mean + half
        out.append(row)
    return out


def series_rows(
    members: Sequence[Dict[int, List[Dict]]], revolutions: Dict[int, float]
) -> List[Dict]:
    """The whole bed's cells (ring ``all``) of every step that all members have, over time:
    members[k][step] = cell_rows of member k at that step; one row per step and species with the
    ensemble values (ensemble_rows) and the step's revolutions."""
    steps = sorted(set.intersection(*(set(m) for m in members)))
    out = []
    for step in steps:
        for row in ensemble_rows([m[step] for m in members]):
            if row["ring"] == "all":
                out.append({"step": step, "revolutions": revolutions.get(step, math.nan), **row})
    return out
