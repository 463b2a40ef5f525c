"""Force networks (Gao et al. 2011, Figs. 7, 8): contact-force and liquid-bridge-force chains and
statistics.

Conventions (LIGGGHTS ``compute pair/gran/local``): ``fx fy fz`` is the total pair force on
particle 1 (contact + cohesion); ``delta = r1 + r2 - |x2 - x1|`` (> 0 overlap). With the unit
normal n = (x2 - x1)/|x2 - x1| pointing from particle 1 to particle 2, a repulsive contact force
has F.n < 0 and an attractive bridge force F.n > 0.

- A pair is a *contact* when delta > 0 (or, without delta, when the distance is below r1 + r2
  from the particle dump; without either, every pair counts as a contact).
- The bridge force b (attractive positive, N) is the pair value named by ``bridge_column`` (or a
  sum "a+b" of values); by default the pack's liquid-bridge history values
  ``lb_fstatic + lb_fviscous`` when the pair dump has them (``history`` in the compute, names
  from the log's pair_style). Without it, only pairs that do not touch can be identified as
  bridges, and their force magnitude |F| is the bridge force.
- The *contact* force of a contact is its normal part with the bridge removed:
  f_c = b - F.n  (repulsive positive; b = 0 when unknown), or |F - b n| with
  ``measure="total"``.
- A pair is a *bridge* when ``lb_state`` > 0 (if present), else b != 0 (with a bridge column),
  else when it does not touch.

Statistics: coordination number Z = 2 N_contacts / N_particles; f/<f> distribution; shares of
large-large / small-small / large-small contacts; bridges per particle 2 N_bridges / N_particles
(and the mean of a per-particle bridge-count column when the particle dump has one).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, Optional

import numpy as np

from .errors import DrumpostError, MissingColumnError, OptionError
from .geometry import DrumGeometry
from .pairs import PairFrame
from .particles import ParticleFrame
from .species import SpeciesSpec

__all__ = [
    "Chains",
    "Networks",
    "build_networks",
    "bridge_chains",
    "bridge_force",
    "network_stats",
    "force_histogram",
]


@dataclass
class Chains:
    """Segments between particle centres in the cross-section, with force magnitudes (N)."""

    p1: np.ndarray  # (M, 2)
    p2: np.ndarray  # (M, 2)
    force: np.ndarray  # (M,)
    id1: Optional[np.ndarray] = None
    id2: Optional[np.ndarray] = None

    @property
    def n(self) -> int:
        return int(self.force.shape[0])

    def subset(self, mask: np.ndarray) -> Chains:
        return Chains(
            self.p1[mask],
            self.p2[mask],
            self.force[mask],
            None if self.id1 is None else self.id1[mask],
            None if self.id2 is None else self.id2[mask],
        )


@dataclass
class Networks:
    contacts: Chains
    bridges: Chains
    bridges_complete: bool  # False: only non-touching bridges could be identified
    step: int
    notes: list = field(default_factory=list)


def _positions(pairs: PairFrame, particles: Optional[ParticleFrame]):
    if pairs.has("x1", "y1", "z1", "x2", "y2", "z2"):
        return pairs.vec("x1", "y1", "z1"), pairs.vec("x2", "y2", "z2")
    if particles is None or particles.ids is None or not pairs.has("id1", "id2"):
        raise MissingColumnError(
            "force chains need particle centres: the pair dump has no 'pos' values, so it needs "
            "'id' values and a particle dump with an 'id' column at the same step",
            pairs.source,
            pairs.header_line,
        )
    return _lookup(particles, pairs.values["id1"], pairs), _lookup(
        particles, pairs.values["id2"], pairs
    )


def _index_of(particles: ParticleFrame, ids: np.ndarray, pairs: PairFrame) -> np.ndarray:
    assert particles.ids is not None
    order = np.argsort(particles.ids)
    sid = particles.ids[order]
    want = ids.astype(np.int64)
    k = np.searchsorted(sid, want)
    k = np.clip(k, 0, max(len(sid) - 1, 0))
    if len(sid) == 0 or np.any(sid[k] != want):
        bad = want[sid[k] != want] if len(sid) else want
        raise MissingColumnError(
            f"pair dump refers to particle id {int(bad[0])} that is not in the particle dump "
            f"{particles.source} (step {particles.step})",
            pairs.source,
            pairs.header_line,
        )
    return order[k]


def _ids_to_index(particles: ParticleFrame, ids: np.ndarray) -> np.ndarray:
    assert particles.ids is not None
    order = np.argsort(particles.ids)
    sid = particles.ids[order]
    k = np.clip(np.searchsorted(sid, ids), 0, max(len(sid) - 1, 0))
    if len(sid) == 0 or np.any(sid[k] != ids):
        raise MissingColumnError(
            "a contact refers to a particle id that is not in the particle "
            f"dump (step {particles.step})",
            particles.source,
        )
    return order[k]


def _lookup(particles: ParticleFrame, ids: np.ndarray, pairs: PairFrame) -> np.ndarray:
    return particles.pos[_index_of(particles, ids, pairs)]


AUTO_BRIDGE = ("lb_fstatic", "lb_fviscous")


def bridge_force(pairs: PairFrame, bridge_column: Optional[str]) -> Optional[np.ndarray]:
    """Signed bridge force (N, attractive positive) per pair, or None if unknown.

    ``bridge_column`` is a pair value name or a sum of names ("lb_fstatic+lb_fviscous"). Without
    it, the pack's liquid-bridge history values lb_fstatic + lb_fviscous are used when present.
    """
    if bridge_column is None:
        if not pairs.has(*AUTO_BRIDGE):
            return None
        names = list(AUTO_BRIDGE)
    else:
        names = [n.strip() for n in bridge_column.split("+") if n.strip()]
    missing = [n for n in names if n not in pairs.values]
    if missing or not names:
        raise MissingColumnError(
            f"bridge-force value(s) {missing or bridge_column!r} not in the pair dump; it "
            f"provides [{' '.join(pairs.values)}] (name history values with --history-names)",
            pairs.source,
            pairs.header_line,
        )
    return np.sum([pairs.values[n] for n in names], axis=0)


def build_networks(
    pairs: PairFrame,
    particles: Optional[ParticleFrame] = None,
    geometry: DrumGeometry = DrumGeometry(),
    bridge_column: Optional[str] = None,
    measure: str = "normal",
) -> Networks:
    """Split a pair frame into contact chains and bridge chains (see module docstring)."""
    if measure not in ("normal", "total"):
        raise OptionError(f"contact force measure must be 'normal' or 'total', got {measure!r}")
    notes = []
    if pairs.n == 0:
        empty = Chains(np.empty((0, 2)), np.empty((0, 2)), np.empty(0))
        return Networks(empty, empty, bridge_column is not None, pairs.step, ["no pairs"])
    x1, x2 = _positions(pairs, particles)
    d = x2 - x1
    dist = np.linalg.norm(d, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        nrm = d / dist[:, None]
    nrm[~np.isfinite(nrm)] = 0.0
    if pairs.has("fx", "fy", "fz"):
        F = pairs.vec("fx", "fy", "fz")
    elif pairs.has("fnx", "fny", "fnz"):
        F = pairs.vec("fnx", "fny", "fnz")
        if measure == "total":
            raise MissingColumnError(
                "measure 'total' needs the 'force' values", pairs.source, pairs.header_line
            )
    else:
        raise MissingColumnError(
            "force chains need 'force' or 'force_normal' pair values; the "
            f"pair dump provides [{' '.join(pairs.values)}]",
            pairs.source,
            pairs.header_line,
        )
    Fn = np.einsum("ij,ij->i", F, nrm)
    if pairs.has("fnx", "fny", "fnz"):
        Fn = np.einsum("ij,ij->i", pairs.vec("fnx", "fny", "fnz"), nrm)
    if pairs.has("delta"):
        touching = pairs.values["delta"] > 0
    elif particles is not None and particles.radius is not None and pairs.has("id1", "id2"):
        r1 = particles.radius[_index_of(particles, pairs.values["id1"], pairs)]
        r2 = particles.radius[_index_of(particles, pairs.values["id2"], pairs)]
        touching = dist < r1 + r2
    else:
        touching = np.ones(pairs.n, dtype=bool)
        notes.append("no delta and no radii: every pair is counted as a contact")
    b_signed = bridge_force(pairs, bridge_column)
    if b_signed is not None:
        b = np.abs(b_signed)
        is_bridge = pairs.values["lb_state"] > 0 if pairs.has("lb_state") else b > 0
        complete = True
    else:
        b_signed = np.zeros(pairs.n)
        b = np.where(touching, 0.0, np.linalg.norm(F, axis=1))
        is_bridge = ~touching
        complete = False
    if measure == "normal":
        fc = np.abs(b_signed - Fn)
    else:
        fc = np.linalg.norm(F - b_signed[:, None] * nrm, axis=1)
    p1, p2 = geometry.project(x1), geometry.project(x2)
    id1 = pairs.values["id1"].astype(np.int64) if pairs.has("id1") else None
    id2 = pairs.values["id2"].astype(np.int64) if pairs.has("id2") else None
    allc = Chains(p1, p2, fc, id1, id2)
    contacts = allc.subset(touching)
    bridges = Chains(p1, p2, b, id1, id2).subset(is_bridge)
    return Networks(contacts, bridges, complete, pairs.step, notes)


def bridge_chains(
    pairs: PairFrame,
    particles: Optional[ParticleFrame] = None,
    geometry: DrumGeometry = DrumGeometry(),
    bridge_column: Optional[str] = None,
) -> Chains:
    """All pairs of a separate bridge-force dump as bridge chains (force: the bridge column,
    else the magnitude of the total pair force)."""
    if pairs.n == 0:
        return Chains(np.empty((0, 2)), np.empty((0, 2)), np.empty(0))
    x1, x2 = _positions(pairs, particles)
    bs = bridge_force(pairs, bridge_column)
    if bs is not None:
        f = np.abs(bs)
    else:
        pairs.require(["fx", "fy", "fz"], "bridge chains")
        f = np.linalg.norm(pairs.vec("fx", "fy", "fz"), axis=1)
    id1 = pairs.values["id1"].astype(np.int64) if pairs.has("id1") else None
    id2 = pairs.values["id2"].astype(np.int64) if pairs.has("id2") else None
    return Chains(geometry.project(x1), geometry.project(x2), f, id1, id2).subset(f > 0)


def force_histogram(force: np.ndarray, bins: int = 40, fmax: float = 5.0):
    """Probability density of f/<f> on [0, fmax]; returns (bin edges, density, <f>)."""
    edges = np.linspace(0.0, fmax, bins + 1)
    if force.size == 0 or not np.mean(force) > 0:
        return edges, np.zeros(bins), 0.0
    mean = float(np.mean(force))
    dens, _ = np.histogram(force / mean, bins=edges)
    dens = dens / (force.size * np.diff(edges))
    return edges, dens, mean


def network_stats(
    net: Networks,
    particles: Optional[ParticleFrame] = None,
    species: SpeciesSpec = SpeciesSpec(),
    bridge_count_column: Optional[str] = None,
) -> Dict[str, object]:
    """Scalar statistics of a network (keys documented in docs/postprocessing.md)."""
    out: Dict[str, object] = {
        "step": net.step,
        "n_contacts": net.contacts.n,
        "n_bridges": net.bridges.n,
        "bridges_complete": net.bridges_complete,
    }
    if particles is not None:
        npart = particles.n
    else:
        ids = [
            c
            for c in (net.contacts.id1, net.contacts.id2, net.bridges.id1, net.bridges.id2)
            if c is not None
        ]
        npart = int(np.unique(np.concatenate(ids)).size) if ids else 0
        out["n_particles_note"] = "particles counted from the pair dump (no particle dump)"
    out["n_particles"] = npart
    out["coordination_number"] = 2.0 * net.contacts.n / npart if npart else float("nan")
    out["bridges_per_particle"] = 2.0 * net.bridges.n / npart if npart else float("nan")
    f = net.contacts.force
    out["mean_contact_force"] = float(f.mean()) if f.size else float("nan")
    out["max_contact_force"] = float(f.max()) if f.size else float("nan")
    out["share_contacts_above_mean"] = float(np.mean(f > f.mean())) if f.size else float("nan")
    fb = net.bridges.force
    out["mean_bridge_force"] = float(fb.mean()) if fb.size else float("nan")
    out["max_bridge_force"] = float(fb.max()) if fb.size else float("nan")
    if particles is not None and net.contacts.id1 is not None and particles.ids is not None:
        try:
            large = (
                species.is_large(particles)
                if particles.radius is not None or species.type_radius
                else species.tracked_mask(particles)
            )
        except DrumpostError:  # no radius / one size: shares cannot be told
            large = None
        if large is not None:
            l1 = large[_ids_to_index(particles, net.contacts.id1)]
            l2 = large[_ids_to_index(particles, net.contacts.id2)]
            nc = max(net.contacts.n, 1)
            out["share_LL"] = float(np.sum(l1 & l2) / nc)
            out["share_SS"] = float(np.sum(~l1 & ~l2) / nc)
            out["share_LS"] = float(np.sum(l1 != l2) / nc)
    if particles is not None:
        col = bridge_count_column
        if col is None:
            col = next((c for c in particles.extra if "bridge" in c.lower()), None)
        if col is not None and col in particles.extra:
            out["bridge_count_column"] = col
            out["mean_bridge_count"] = float(np.mean(particles.extra[col]))
    return out
