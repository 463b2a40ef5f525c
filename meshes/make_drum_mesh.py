#!/usr/bin/env python3
"""Generate the STL surface of a thin horizontal drum (cylindrical shell + two end plates).

Geometry (the convention of cases/drum_common.in): the drum axis is the y axis through the
origin, the shell is the cylinder x^2 + z^2 = R^2 for -L/2 <= y <= L/2, the end plates are the
disks y = -L/2 and y = +L/2 of radius R.  Lengths are written in metres.

Faceting: the shell circle is replaced by a regular polygon with N vertices (a multiple of 4,
so that there are vertices on the x and z axes).  The largest distance between the true circle
and a chord (the sagitta) is

    s = R (1 - cos(pi / N))            (exact;  ~ R pi^2 / (2 N^2) for large N)

and N is the smallest multiple of 4 with s <= f * r_small, where r_small is the radius of the
small particles (1 mm in the paper) and f the allowed fraction (default 1 %).  The polygon is
inscribed, so the faceted wall is never outside the true circle: the drum loses at most
s/R of its radius (area change <= 2 s / R).

The end plates are flat, so any triangulation is exact; they are meshed with concentric rings
whose vertex count grows linearly with the radius, which keeps all triangles of a similar
shape (aspect ratio ~ `--plate-aspect`) instead of a fan of needle triangles at the centre.
The outer ring of each plate uses the same N vertices as the shell, so the surface is closed.

Usage:  make_drum_mesh.py --diameter 0.5 --thickness 0.015 -o meshes/drum_D500.stl
"""
from __future__ import annotations

import argparse
import math
import struct
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class DrumSpec:
    """Drum geometry and faceting tolerance (SI units)."""

    diameter: float  # inner diameter D [m]
    thickness: float  # axial length L [m]
    small_radius: float = 1.0e-3  # radius of the small particles [m]
    sagitta_fraction: float = 0.01  # allowed faceting error as a fraction of small_radius
    plate_aspect: float = 8.0  # radial spacing of plate rings / facet chord length
    axial_segments: int = 1  # shell facets across the thickness

    def __post_init__(self) -> None:
        if self.axial_segments < 1:
            raise ValueError(f"axial_segments must be >= 1 (got {self.axial_segments!r})")
        for name in ("diameter", "thickness", "small_radius", "sagitta_fraction", "plate_aspect"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be > 0 (got {getattr(self, name)!r})")
        if self.sagitta_fraction * self.small_radius >= self.diameter / 2.0:
            raise ValueError("sagitta_fraction * small_radius must be smaller than the drum radius")

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter


def sagitta(radius: float, n_segments: int) -> float:
    """Largest gap between a circle of `radius` and its inscribed regular n-gon [m]."""
    return radius * (1.0 - math.cos(math.pi / n_segments))


def segments_for_tolerance(radius: float, tol: float) -> int:
    """Smallest multiple of 4 (>= 8) whose inscribed polygon has sagitta <= tol."""
    n = max(8, int(math.ceil(math.pi / math.acos(1.0 - tol / radius))))
    n += (-n) % 4
    while sagitta(radius, n) > tol:  # guard against rounding at the boundary
        n += 4
    return n


def ring_points(radius: float, n: int) -> np.ndarray:
    """(n, 2) array of (x, z) points on a circle, starting on +x, counter-clockwise."""
    phi = 2.0 * np.pi * np.arange(n) / n
    return np.column_stack((radius * np.cos(phi), radius * np.sin(phi)))


def stitch_rings(n_in: int, n_out: int) -> list[tuple[int, int, int]]:
    """Triangulate the annulus between two rings (index pairs ('i', k) / ('o', k) encoded as
    inner k -> k, outer k -> n_in + k) by walking both rings in angle order."""
    tris: list[tuple[int, int, int]] = []
    a = b = 0
    while a < n_in or b < n_out:
        ia, ib = a % n_in, b % n_out
        next_a = (a + 1) / n_in
        next_b = (b + 1) / n_out
        if b >= n_out or (a < n_in and next_a <= next_b):
            tris.append((ia, (a + 1) % n_in, n_in + ib))
            a += 1
        else:
            tris.append((ia, n_in + (b + 1) % n_out, n_in + ib))
            b += 1
    return tris


def plate_triangulation(radius: float, n_outer: int, aspect: float) -> tuple[np.ndarray, np.ndarray]:
    """Disk of given radius: vertices (m, 2) in (x, z) and triangles (t, 3).

    Ring k (k = 1..M) has ~ n_outer*k/M vertices; the outer ring has exactly n_outer vertices,
    identical to ring_points(radius, n_outer)."""
    chord = 2.0 * radius * math.sin(math.pi / n_outer)
    n_rings = max(1, int(round(radius / (aspect * chord))))
    verts = [np.zeros((1, 2))]
    counts = [1]
    for k in range(1, n_rings + 1):
        n_k = n_outer if k == n_rings else max(6, int(round(n_outer * k / n_rings)))
        verts.append(ring_points(radius * k / n_rings, n_k))
        counts.append(n_k)
    offsets = np.cumsum([0] + counts)
    tris: list[tuple[int, int, int]] = []
    # centre fan to the first ring
    n1 = counts[1]
    for j in range(n1):
        tris.append((0, offsets[1] + j, offsets[1] + (j + 1) % n1))
    for k in range(1, n_rings):
        n_in, n_out = counts[k], counts[k + 1]
        for t in stitch_rings(n_in, n_out):
            tris.append(tuple(offsets[k] + v if v < n_in else offsets[k + 1] + (v - n_in) for v in t))
    return np.vstack(verts), np.asarray(tris, dtype=np.int64)


def drum_triangles(spec: DrumSpec) -> tuple[np.ndarray, int]:
    """All facets as an (n, 3, 3) array of vertex coordinates, and the shell segment count N."""
    R, half = spec.radius, 0.5 * spec.thickness
    n_seg = segments_for_tolerance(R, spec.sagitta_fraction * spec.small_radius)
    n_axial = spec.axial_segments
    ring = ring_points(R, n_seg)  # (x, z)
    ys = np.linspace(-half, half, n_axial + 1)

    facets = []
    # shell: quads between consecutive polygon vertices and consecutive axial stations,
    # oriented so that the normal points to the axis (into the drum)
    j = np.arange(n_seg)
    jn = (j + 1) % n_seg
    for a in range(n_axial):
        y0, y1 = ys[a], ys[a + 1]
        p00 = np.column_stack((ring[j, 0], np.full(n_seg, y0), ring[j, 1]))
        p10 = np.column_stack((ring[jn, 0], np.full(n_seg, y0), ring[jn, 1]))
        p01 = np.column_stack((ring[j, 0], np.full(n_seg, y1), ring[j, 1]))
        p11 = np.column_stack((ring[jn, 0], np.full(n_seg, y1), ring[jn, 1]))
        facets.append(np.stack((p00, p01, p10), axis=1))
        facets.append(np.stack((p10, p01, p11), axis=1))

    pv, pt = plate_triangulation(R, n_seg, spec.plate_aspect)
    for y, flip in ((-half, False), (half, True)):
        v3 = np.column_stack((pv[:, 0], np.full(len(pv), y), pv[:, 1]))
        tri = v3[pt]
        if flip:
            tri = tri[:, ::-1, :]
        facets.append(tri)
    allf = np.concatenate(facets, axis=0)
    return _orient_inward(allf), n_seg


def _orient_inward(tri: np.ndarray) -> np.ndarray:
    """Flip facets whose normal points away from the drum centre (origin)."""
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    centroid = tri.mean(axis=1)
    outward = np.einsum("ij,ij->i", n, centroid) > 0.0
    tri = tri.copy()
    tri[outward] = tri[outward][:, ::-1, :]
    return tri


def facet_normals(tri: np.ndarray) -> np.ndarray:
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def write_stl(path: Path, tri: np.ndarray, name: str, ascii_format: bool) -> None:
    normals = facet_normals(tri)
    path.parent.mkdir(parents=True, exist_ok=True)
    if ascii_format:
        with path.open("w") as f:
            f.write(f"solid {name}\n")
            for nrm, t in zip(normals, tri):
                f.write(f"facet normal {nrm[0]:.6e} {nrm[1]:.6e} {nrm[2]:.6e}\nouter loop\n")
                for v in t:
                    f.write(f"vertex {v[0]:.9e} {v[1]:.9e} {v[2]:.9e}\n")
                f.write("endloop\nendfacet\n")
            f.write(f"endsolid {name}\n")
        return
    # binary: 80-byte header (must not start with "solid"), uint32 count, 50 bytes per facet
    rec = np.zeros(len(tri), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    rec["n"] = normals
    rec["v"] = tri
    header = f"binary STL {name}".encode()[:80].ljust(80, b" ")
    with path.open("wb") as f:
        f.write(header)
        f.write(struct.pack("<I", len(tri)))
        f.write(rec.tobytes())


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--diameter", type=float, required=True, help="inner drum diameter D [m]")
    p.add_argument("--thickness", type=float, default=0.015, help="axial drum length L [m]")
    p.add_argument("--small-radius", type=float, default=1.0e-3,
                   help="radius of the small particles [m], reference for the faceting error")
    p.add_argument("--sagitta-fraction", type=float, default=0.01,
                   help="allowed sagitta as a fraction of --small-radius")
    p.add_argument("--plate-aspect", type=float, default=8.0,
                   help="end-plate triangles: radial ring spacing / shell chord")
    p.add_argument("--axial-segments", type=int, default=1,
                   help="shell facets across the thickness (flat in y, so 1 is exact)")
    p.add_argument("--ascii", action="store_true", help="write ASCII STL (default: binary)")
    p.add_argument("-o", "--output", type=Path, required=True, help="output STL file")
    return p.parse_args(argv)


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    try:
        spec = DrumSpec(args.diameter, args.thickness, args.small_radius,
                        args.sagitta_fraction, args.plate_aspect, args.axial_segments)
    except ValueError as exc:
        print(f"make_drum_mesh.py: error: {exc}", file=sys.stderr)
        return 2
    tri, n_seg = drum_triangles(spec)
    write_stl(args.output, tri, args.output.stem, args.ascii)
    s = sagitta(spec.radius, n_seg)
    print(f"{args.output}: D = {spec.diameter:g} m, L = {spec.thickness:g} m, "
          f"N = {n_seg} shell segments, {len(tri)} facets, sagitta = {s:.3e} m "
          f"= {100.0 * s / spec.small_radius:.2f} % of r_small")
    return 0


if __name__ == "__main__":
    sys.exit(main())
