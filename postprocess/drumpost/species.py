"""Which particles are "the species" of the segregation index, and their equivalent counts.

Species can be identified by particle ``type`` or by ``radius`` (``--species-by``). The paper's
system has two sizes (2 mm and 4 mm); by radius, particles larger than the split radius (default:
geometric mean of the smallest and largest radius in the frame) are "large". By type, the tracked
species is a set of type numbers.

Equivalent-particle counts (Gao et al. 2011, Eq. 7): the smallest diameter is the unit and a
particle of diameter d counts (d / d_small)**3, i.e. its volume in units of a small particle's
volume.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, FrozenSet, Optional

import numpy as np

from .errors import MissingColumnError, OptionError
from .particles import ParticleFrame

__all__ = ["SpeciesSpec", "parse_type_radius"]


def parse_type_radius(text: Optional[str]) -> Optional[Dict[int, float]]:
    """Parse ``"1=0.002,2=0.001"`` (type=radius in m)."""
    if not text:
        return None
    out: Dict[int, float] = {}
    for part in text.split(","):
        try:
            t, r = part.split("=")
            out[int(t)] = float(r)
        except ValueError:
            raise OptionError(
                f"--type-radius expects TYPE=RADIUS[,TYPE=RADIUS...], got {part!r}"
            ) from None
        if not out[int(t)] > 0:
            raise OptionError(f"--type-radius: radius of type {t} must be > 0 (m), got {r}")
    return out


@dataclass(frozen=True)
class SpeciesSpec:
    """How to tell the tracked species and the particle sizes.

    by: "radius" or "type".
    tracked: for by="radius", "large" or "small"; for by="type", ignored (use ``types``).
    types: tracked type numbers when by="type".
    split_radius: radius (m) separating small from large; None = geometric mean of min and max.
    d_small: unit diameter (m) of the equivalent counts; None = smallest diameter in the frame.
    type_radius: radius per type, used when the dump has no radius column.
    """

    by: str = "radius"
    tracked: str = "large"
    types: FrozenSet[int] = frozenset({1})
    split_radius: Optional[float] = None
    d_small: Optional[float] = None
    type_radius: Optional[Dict[int, float]] = None

    def __post_init__(self) -> None:
        if self.by not in ("radius", "type"):
            raise OptionError(f"species must be identified by 'radius' or 'type', got {self.by!r}")
        if self.tracked not in ("large", "small"):
            raise OptionError(f"tracked species must be 'large' or 'small', got {self.tracked!r}")
        if self.split_radius is not None and not self.split_radius > 0:
            raise OptionError(f"split radius must be > 0 (m), got {self.split_radius!r}")
        if self.d_small is not None and not self.d_small > 0:
            raise OptionError(f"small diameter must be > 0 (m), got {self.d_small!r}")

    def tracked_label(self) -> str:
        """The tracked species in words: 'large particles', 'type 1 particles', ..."""
        if self.by == "radius":
            return f"{self.tracked} particles"
        t = sorted(self.types)
        return f"type{'s' if len(t) > 1 else ''} {', '.join(map(str, t))} particles"

    def radii(self, frame: ParticleFrame) -> np.ndarray:
        if frame.radius is not None:
            return frame.radius
        if self.type_radius is not None:
            types = frame.require("types", "radii from --type-radius")
            missing = sorted(set(np.unique(types).tolist()) - set(self.type_radius))
            if missing:
                raise OptionError(f"--type-radius gives no radius for type(s) {missing}")
            lut = np.zeros(int(types.max()) + 1)
            for t, r in self.type_radius.items():
                if t < lut.size:
                    lut[t] = r
            return lut[types]
        raise MissingColumnError(
            "the equivalent-particle weights need particle sizes: the dump has no 'radius' "
            f"column (columns: [{' '.join(frame.columns)}]); add radius to the dump or pass "
            "--type-radius TYPE=R,...",
            frame.source,
            frame.header_line,
        )

    def split(self, radius: np.ndarray) -> float:
        if self.split_radius is not None:
            return self.split_radius
        rmin, rmax = float(radius.min()), float(radius.max())
        if rmax <= rmin * (1 + 1e-9):
            raise OptionError(
                "species by radius needs two particle sizes, but all radii are "
                f"{rmin:g} m; use --species-by type"
            )
        return float(np.sqrt(rmin * rmax))

    def is_large(self, frame: ParticleFrame) -> np.ndarray:
        """Boolean array: particle larger than the split radius."""
        r = self.radii(frame)
        return r > self.split(r)

    def tracked_mask(self, frame: ParticleFrame) -> np.ndarray:
        """Boolean array: particle belongs to the tracked species."""
        if self.by == "type":
            types = frame.require("types", "species by type")
            return np.isin(types, np.fromiter(self.types, dtype=np.int64))
        large = self.is_large(frame)
        return large if self.tracked == "large" else ~large

    def weights(self, frame: ParticleFrame) -> np.ndarray:
        """Equivalent-particle count of every particle, (d / d_small)**3 (Gao et al. 2011,
        Eq. 7)."""
        r = self.radii(frame)
        d_small = self.d_small if self.d_small is not None else 2.0 * float(r.min())
        return (2.0 * r / d_small) ** 3
