"""Drum geometry: where the axis is and how big the cross-section is.

Defaults are the cases' geometry (Gao et al. 2011, section 3): axis along y through x = z = 0, inner
diameter 500 mm, so the cross-section is the x-z plane with x to the right and z up.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Tuple

import numpy as np

from .errors import OptionError

__all__ = ["DrumGeometry"]

_PLANES = {"x": (1, 2), "y": (0, 2), "z": (0, 1)}
_NAMES = {"x": ("y", "z"), "y": ("x", "z"), "z": ("x", "y")}


@dataclass(frozen=True)
class DrumGeometry:
    """Drum axis direction, centre of the cross-section (m) and inner radius (m)."""

    axis: str = "y"
    centre: Tuple[float, float] = (0.0, 0.0)
    radius: float = 0.25

    def __post_init__(self) -> None:
        if self.axis not in _PLANES:
            raise OptionError(f"drum axis must be one of x, y, z, got {self.axis!r}")
        if not (self.radius > 0 and np.isfinite(self.radius)):
            raise OptionError(f"drum radius must be a positive length in m, got {self.radius!r}")

    @property
    def plane_names(self) -> Tuple[str, str]:
        """Names of the two cross-section coordinates (horizontal, vertical)."""
        return _NAMES[self.axis]

    def project(self, pos: np.ndarray) -> np.ndarray:
        """(N, 3) positions -> (N, 2) cross-section coordinates relative to the drum centre."""
        i, j = _PLANES[self.axis]
        out = np.empty((pos.shape[0], 2), dtype=np.float64)
        out[:, 0] = pos[:, i] - self.centre[0]
        out[:, 1] = pos[:, j] - self.centre[1]
        return out

    def axial(self, pos: np.ndarray) -> np.ndarray:
        """Coordinate along the drum axis."""
        return pos[:, "xyz".index(self.axis)]
