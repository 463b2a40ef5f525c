"""Final segregation pattern: petal vs moon, with the number of petals.

Rule (documented in docs/postprocessing.md):

1. Pattern centre c = volume-weighted centroid of the bed in the cross-section.
2. Polar coordinates (r, theta) about c, ``n_theta`` angular bins. In each bin the bed extent
   R(theta) is the 98th percentile of r; rho = r / R(theta) maps the (non-circular) bed onto the
   unit disc, so that rings rho in [rho_k, rho_k+1) are closed loops inside the bed.
3. On each ring of ``ring_edges`` the large-particle volume fraction f(theta) is taken per bin and
   its angular Fourier amplitudes A_m = 2 |(1/n) sum_k (f_k - mean f) exp(-i m theta_k)|.
   The noise level of A_m for a random mix is 2 sigma / sqrt(n) with sigma^2 the mean binomial
   variance f(1 - f)/n_eff of a bin (n_eff = effective particle count, (sum w)^2 / sum w^2).
4. Spectrum P_m = mean of A_m over the rings; m* = argmax P_m for m in [3, m_max] (m = 1, 2
   describe an off-centre or elongated core -- the bed and its core are not circular -- not
   petals).
   **petal** with m* petals if P_m* > max(``min_amplitude``, 4 x noise);
   otherwise **moon** if the core is small-rich:
   f(rho > 0.7) - f(rho < 0.5) > ``min_core_contrast``;
   otherwise **mixed**.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict, List, Optional, Sequence

import numpy as np

from .errors import OptionError
from .geometry import DrumGeometry
from .particles import ParticleFrame
from .species import SpeciesSpec

__all__ = ["PatternResult", "classify_pattern", "angular_spectrum"]


@dataclass
class PatternResult:
    kind: str  # "petal", "moon" or "mixed"
    n_petals: int  # 0 unless petal
    dominant_mode: int
    dominant_amplitude: float
    noise_amplitude: float
    core_contrast: float
    spectrum: List[float] = field(default_factory=list)  # P_m for m = 0..m_max
    centre: tuple = (0.0, 0.0)

    def as_dict(self) -> Dict[str, object]:
        return {
            "pattern": self.kind,
            "n_petals": self.n_petals,
            "dominant_mode": self.dominant_mode,
            "dominant_amplitude": self.dominant_amplitude,
            "noise_amplitude": self.noise_amplitude,
            "core_contrast": self.core_contrast,
            "centre_x": self.centre[0],
            "centre_z": self.centre[1],
        }


def angular_spectrum(
    theta_bin: np.ndarray, w: np.ndarray, large: np.ndarray, n_theta: int, m_max: int
):
    """Fourier amplitudes of the large fraction over angular bins, and their noise level."""
    W = np.bincount(theta_bin, weights=w, minlength=n_theta)
    W2 = np.bincount(theta_bin, weights=w * w, minlength=n_theta)
    L = np.bincount(theta_bin, weights=np.where(large, w, 0.0), minlength=n_theta)
    if np.any(W <= 0):
        return None
    f = L / W
    n_eff = W * W / W2
    sigma2 = float(np.mean(f.mean() * (1 - f.mean()) / n_eff))
    th = (np.arange(n_theta) + 0.5) * 2 * np.pi / n_theta
    m = np.arange(m_max + 1)
    c = (np.exp(-1j * np.outer(m, th)) @ (f - f.mean())) / n_theta
    return 2 * np.abs(c), 2 * np.sqrt(sigma2 / n_theta), f


def _polar_bins(
    frame: ParticleFrame, species: SpeciesSpec, geometry: DrumGeometry, n_theta: int, m_max: int
):
    """Weights, large mask, bed centroid, angular bin and rho = r / R(theta) per particle."""
    xz = geometry.project(frame.pos)
    w = species.weights(frame)
    large = species.is_large(frame)
    c = (w[:, None] * xz).sum(axis=0) / w.sum()
    d = xz - c
    r = np.hypot(d[:, 0], d[:, 1])
    theta = np.mod(np.arctan2(d[:, 1], d[:, 0]), 2 * np.pi)
    tb = np.minimum((theta / (2 * np.pi) * n_theta).astype(np.int64), n_theta - 1)
    R = np.zeros(n_theta)
    for k in range(n_theta):
        rk = r[tb == k]
        R[k] = np.percentile(rk, 98) if rk.size else np.nan
    if np.any(~np.isfinite(R)) or np.any(R <= 0):
        raise OptionError(
            f"pattern classification needs particles in every one of {n_theta} directions "
            f"around the bed centroid; the bed of {frame.n} particles is too sparse"
            + _fewer_bins_hint(n_theta, m_max)
        )
    return w, large, c, tb, r / R[tb]


def _fewer_bins_hint(n_theta: int, m_max: int) -> str:
    least = 2 * m_max + 1
    if n_theta > least:
        return (
            f" ({n_theta} angular bins; 'drumpost pattern --n-theta' allows down to "
            f"2 x --m-max + 1 = {least})"
        )
    return (
        f" ({n_theta} angular bins, the fewest for modes up to {m_max}; 'drumpost pattern' "
        "allows fewer bins only with a smaller --m-max)"
    )


def _classify(
    frame: ParticleFrame,
    species: SpeciesSpec,
    geometry: DrumGeometry,
    n_theta: int,
    ring_edges: Sequence[float],
    m_max: int,
    min_amplitude: float,
    min_core_contrast: float,
) -> PatternResult:
    if n_theta < 2 * m_max + 1:
        raise OptionError(
            f"--n-theta ({n_theta}) must be at least 2 x --m-max + 1 ({2 * m_max + 1})"
        )
    w, large, c, tb, rho = _polar_bins(frame, species, geometry, n_theta, m_max)
    spectra, noises = [], []
    for lo, hi in zip(ring_edges[:-1], ring_edges[1:]):
        sel = (rho >= lo) & (rho < hi)
        res = angular_spectrum(tb[sel], w[sel], large[sel], n_theta, m_max)
        if res is not None:
            spectra.append(res[0])
            noises.append(res[1])
    if not spectra:
        raise OptionError(
            "no ring of the pattern analysis has particles in every angular bin"
            + _fewer_bins_hint(n_theta, m_max)
        )
    P = np.mean(spectra, axis=0)
    noise = float(np.mean(noises))
    m_star = int(3 + np.argmax(P[3:]))
    inner, outer = rho < 0.5, rho > 0.7
    f_in = float(np.sum(w[inner & large]) / max(np.sum(w[inner]), 1e-300))
    f_out = float(np.sum(w[outer & large]) / max(np.sum(w[outer]), 1e-300))
    contrast = f_out - f_in
    if P[m_star] > max(min_amplitude, 4 * noise):
        kind, npet = "petal", m_star
    elif contrast > min_core_contrast:
        kind, npet = "moon", 0
    else:
        kind, npet = "mixed", 0
    return PatternResult(
        kind=kind,
        n_petals=npet,
        dominant_mode=m_star,
        dominant_amplitude=float(P[m_star]),
        noise_amplitude=noise,
        core_contrast=contrast,
        spectrum=[float(v) for v in P],
        centre=(float(c[0]), float(c[1])),
    )


def classify_pattern(
    frame: ParticleFrame,
    species: SpeciesSpec = SpeciesSpec(),
    geometry: DrumGeometry = DrumGeometry(),
    n_theta: Optional[int] = None,
    ring_edges: Sequence[float] = (0.55, 0.7, 0.85, 1.0),
    m_max: int = 12,
    min_amplitude: float = 0.08,
    min_core_contrast: float = 0.15,
) -> PatternResult:
    """Classify the pattern of one frame (usually the last).

    ``n_theta`` None: 36 angular bins, fewer (30, then 2 m_max + 1) if a sparse bed leaves a bin
    empty."""
    args = (ring_edges, m_max, min_amplitude, min_core_contrast)
    if n_theta is not None:
        return _classify(frame, species, geometry, n_theta, *args)
    last: Optional[Exception] = None
    for nt in sorted({36, 30, 2 * m_max + 1}, reverse=True):
        if nt < 2 * m_max + 1:
            continue
        try:
            return _classify(frame, species, geometry, nt, *args)
        except OptionError as exc:
            last = exc
    assert last is not None
    raise last
