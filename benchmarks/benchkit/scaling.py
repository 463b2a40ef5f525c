"""Paper estimate of MPI scaling for the thin drum from a settled state (no runs needed).

LIGGGHTS-PUBLIC 3.8.0 has no load balancing (no `balance` command, no `fix balance`): the
`processors` grid cuts the box into equal slabs, so a rank's work follows the particles (and
their contacts) inside its slab. For a grid Px x 1 x Pz (never cut along the thin axis y) this
module counts, from the particle positions of a state,
  * imbalance  = max / mean of the per-rank cost, with the cost of a particle taken as its
                 number of neighbours within (r_i + r_j + skin) (a proxy for pair work);
  * ghosts     = particles within the neighbour cutoff of a cut (copied every step), per rank;
and combines them into an efficiency estimate
  E(P) = 1 / imbalance * 1 / (1 + c_ghost * ghosts_max / local_max),
where c_ghost = (cost of one ghost per step) / (cost of one local particle per step) is taken
from the measured 1 -> 2 rank run (benchmarks/README.md states the value used).
The bed is also rotated about the drum axis by a dynamic angle of repose to mimic the
rotating state (the settled state is flat).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass
class GridEstimate:
    grid: tuple[int, int, int]
    ranks: int
    imbalance: float
    ghosts_max: int
    local_max: int
    efficiency: float


def read_state(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions, radii and box (3 x 2) of a LAMMPS data file written by states.write_data or
    LIGGGHTS write_data (atom_style granular: id type diameter density x y z ...)."""
    lines = Path(path).read_text().splitlines()
    box = np.zeros((3, 2))
    natoms = 0
    for ln in lines[:30]:
        w = ln.split()
        if len(w) >= 2 and w[1] == "atoms":
            natoms = int(w[0])
        for d, ax in enumerate("xyz"):
            if ln.endswith(f"{ax}lo {ax}hi"):
                box[d] = [float(w[0]), float(w[1])]
    start = next(i for i, ln in enumerate(lines) if ln.strip().startswith("Atoms")) + 2
    data = np.array([ln.split()[:7] for ln in lines[start : start + natoms]], dtype=float)
    return data[:, 4:7], 0.5 * data[:, 2], box


def estimate(
    x: np.ndarray,
    r: np.ndarray,
    box: np.ndarray,
    grids: list[tuple[int, int, int]],
    skin: float = 0.0005,
    tilt_deg: float = 30.0,
    c_ghost: float = 0.3,
    mixed: bool = False,
    balanced: bool = False,
) -> list[GridEstimate]:
    """mixed=True: the cost field of a mixed bed, approximated by averaging the segregated state
    with its mirror image x -> -x (each particle counted twice with half weight).
    balanced=True: every cut axis of a P x 1 x Q grid cut at the quantiles of the particle count
    along it (its marginal), as fix balance/slab does for slabs (grids cut along y are skipped)."""
    from scipy.spatial import cKDTree  # scipy: in the venv's test extras (postprocess[test])

    rmax = float(r.max())
    tree = cKDTree(x)
    pairs = tree.query_pairs(2.0 * rmax + skin, output_type="ndarray")
    d = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
    keep = d <= r[pairs[:, 0]] + r[pairs[:, 1]] + skin
    cost = np.bincount(pairs[keep, 0], minlength=len(x)) + np.bincount(
        pairs[keep, 1], minlength=len(x)
    )
    cost = cost.astype(float) + 1.0  # + the particle's own integration
    weight = np.ones(len(x))
    if mixed:
        x = np.vstack([x, x * np.array([-1.0, 1.0, 1.0])])
        cost = np.r_[cost, cost] * 0.5
        weight = np.full(len(x), 0.5)
    t = math.radians(tilt_deg)  # the rotating bed's surface inclination
    rot = np.array(
        [[math.cos(t), 0.0, -math.sin(t)], [0.0, 1.0, 0.0], [math.sin(t), 0.0, math.cos(t)]]
    )
    x = x @ rot.T
    cut = 2.0 * rmax + skin
    out = []
    for g in grids:
        edges = [np.linspace(box[k, 0], box[k, 1], g[k] + 1) for k in range(3)]
        if balanced:
            if g[1] != 1:
                continue
            for k in (0, 2):
                edges[k] = quantile_edges(x[:, k], weight, g[k], box[k])
        idx = [
            np.clip(np.searchsorted(edges[k], x[:, k], side="right") - 1, 0, g[k] - 1)
            for k in range(3)
        ]
        rank = (idx[0] * g[1] + idx[1]) * g[2] + idx[2]
        P = g[0] * g[1] * g[2]
        work = np.bincount(rank, weights=cost, minlength=P)
        local = np.bincount(rank, weights=weight, minlength=P)
        ghosts = np.zeros(P)
        for k in (0, 2):
            if g[k] == 1:
                continue
            for e in edges[k][1:-1]:
                near = np.abs(x[:, k] - e) < cut
                ghosts += np.bincount(
                    rank[near], weights=weight[near], minlength=P
                )  # sent to the neighbour
        imb = float(work.max() / work.mean())
        lm = int(local.max())
        gm = int(ghosts.max())
        eff = 1.0 / imb / (1.0 + c_ghost * gm / max(lm, 1))
        out.append(GridEstimate(g, P, imb, gm, lm, eff))
    return out


def quantile_edges(coord: np.ndarray, w: np.ndarray, n: int, lim: np.ndarray) -> np.ndarray:
    """n + 1 cut positions along one axis with equal weight between neighbouring cuts (the
    rule of fix balance/slab, applied to each cut axis of a tensor grid)."""
    if n == 1:
        return np.array([lim[0], lim[1]])
    order = np.argsort(coord)
    c = np.cumsum(w[order])
    q = [coord[order[np.searchsorted(c, c[-1] * k / n)]] for k in range(1, n)]
    return np.array([lim[0], *q, lim[1]])


def work_median_x(x: np.ndarray, r: np.ndarray, skin: float = 0.0005) -> float:
    """x position that splits the pair-work proxy (neighbours within r_i + r_j + skin, + 1 per
    particle) into two equal halves."""
    from scipy.spatial import cKDTree

    tree = cKDTree(x)
    pairs = tree.query_pairs(2.0 * float(r.max()) + skin, output_type="ndarray")
    d = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
    keep = d <= r[pairs[:, 0]] + r[pairs[:, 1]] + skin
    cost = (
        np.bincount(pairs[keep, 0], minlength=len(x))
        + np.bincount(pairs[keep, 1], minlength=len(x))
        + 1.0
    )
    order = np.argsort(x[:, 0])
    c = np.cumsum(cost[order])
    return float(x[order[np.searchsorted(c, 0.5 * c[-1])], 0])


def shifted_box_state(state: Path, out: Path) -> float:
    """Copy of a data file whose x extent is re-centred on the work median, so that the
    equal-width 2-slab grid of LIGGGHTS-PUBLIC cuts there (a static balance: the box may extend
    into empty space at no cost). Returns the cut position."""
    x, r, box = read_state(state)
    xm = work_median_x(x, r)
    half = max(xm - box[0, 0], box[0, 1] - xm)
    lines = Path(state).read_text().splitlines()
    for i, ln in enumerate(lines[:30]):
        if ln.endswith("xlo xhi"):
            lines[i] = f"{xm - half:.10e} {xm + half:.10e} xlo xhi"
    Path(out).write_text("\n".join(lines) + "\n")
    return xm
