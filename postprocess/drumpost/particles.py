"""Particle frames: positions, radii, types of one dump frame, whatever the file format.

Columns are found by their header names (``ITEM: ATOMS id type radius x y z vx vy vz ...``), not by
position. Recognised names:

- ``id``; ``type``; ``radius`` (or ``diameter``, halved);
- positions ``x y z`` (or unwrapped ``xu yu zu``, or scaled ``xs ys zs``, un-scaled with the box);
- velocities ``vx vy vz``;
- every other column is kept in :attr:`ParticleFrame.extra` under its header name (for example a
  per-particle bridge count ``f_bridgecount`` or ``c_nbridges``).

``.vtu`` files (``dump custom/vtk`` with a ``.vtu`` suffix) are read with meshio: points are the
positions, point arrays keep their names, 3-component arrays ``v`` / ``vel`` become ``vx vy vz``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterator, List, Optional, Sequence

import numpy as np

from .dumpio import TextFrame, iter_text_frames
from .errors import DumpFormatError, MissingColumnError, PathLike

__all__ = [
    "ParticleFrame",
    "particle_frame_from_text",
    "read_vtu_particles",
    "iter_particle_frames",
    "step_from_filename",
]


@dataclass
class ParticleFrame:
    """Per-particle arrays of one frame (SI units as written by LIGGGHTS)."""

    step: int
    pos: np.ndarray  # (N, 3)
    ids: Optional[np.ndarray] = None  # (N,) int64
    types: Optional[np.ndarray] = None  # (N,) int64
    radius: Optional[np.ndarray] = None  # (N,)
    vel: Optional[np.ndarray] = None  # (N, 3)
    time: Optional[float] = None
    extra: Dict[str, np.ndarray] = field(default_factory=dict)
    source: str = ""
    header_line: Optional[int] = None
    columns: List[str] = field(default_factory=list)

    @property
    def n(self) -> int:
        return int(self.pos.shape[0])

    def require(self, what: str, purpose: str) -> np.ndarray:
        """Return ``ids``/``types``/``radius``/``vel`` or raise a MissingColumnError."""
        value = getattr(self, what)
        if value is None:
            wanted = {
                "ids": "id",
                "types": "type",
                "radius": "radius (or diameter)",
                "vel": "vx vy vz",
            }[what]
            raise MissingColumnError(
                f"{purpose} needs the column '{wanted}', but the dump has only "
                f"[{' '.join(self.columns)}]",
                self.source,
                self.header_line,
            )
        return value


_POS_SETS = (("x", "y", "z", False), ("xu", "yu", "zu", False), ("xs", "ys", "zs", True))


def particle_frame_from_text(tf: TextFrame) -> ParticleFrame:
    """Map a ``dump custom`` frame to a ParticleFrame by column names."""
    cols = {name: i for i, name in enumerate(tf.columns)}
    used = set()
    pos = None
    for cx, cy, cz, scaled in _POS_SETS:
        if cx in cols and cy in cols and cz in cols:
            pos = tf.data[:, [cols[cx], cols[cy], cols[cz]]].copy()
            if scaled:
                if tf.box is None:
                    raise DumpFormatError(
                        "scaled coordinates xs ys zs need BOX BOUNDS", tf.path, tf.header_line
                    )
                lo, hi = tf.box[:, 0], tf.box[:, 1]
                pos = lo + pos * (hi - lo)
            used.update((cx, cy, cz))
            break
    if pos is None:
        raise MissingColumnError(
            "particle positions need columns 'x y z' (or 'xu yu zu' / 'xs ys zs'); header has "
            f"[{' '.join(tf.columns)}]",
            tf.path,
            tf.header_line,
        )

    def get(name: str) -> Optional[np.ndarray]:
        if name in cols:
            used.add(name)
            return tf.data[:, cols[name]]
        return None

    ids = get("id")
    types = get("type")
    radius = get("radius")
    if radius is None:
        dia = get("diameter")
        radius = None if dia is None else 0.5 * dia
    vel = None
    if all(c in cols for c in ("vx", "vy", "vz")):
        vel = tf.data[:, [cols["vx"], cols["vy"], cols["vz"]]].copy()
        used.update(("vx", "vy", "vz"))
    extra = {name: tf.data[:, i] for name, i in cols.items() if name not in used}
    if radius is not None and tf.n and not np.all(radius > 0):
        bad = int(np.argmax(~(radius > 0)))
        line = tf.header_line + 1 + bad if tf.header_line else None
        raise DumpFormatError(f"radius must be > 0, found {radius[bad]!r}", tf.path, line)
    _check_finite(pos, ids, tf)
    return ParticleFrame(
        step=tf.step,
        time=tf.time,
        pos=pos,
        ids=None if ids is None else ids.astype(np.int64),
        types=None if types is None else types.astype(np.int64),
        radius=None if radius is None else radius.copy(),
        vel=vel,
        extra=extra,
        source=tf.path,
        header_line=tf.header_line,
        columns=list(tf.columns),
    )


def _check_finite(pos: np.ndarray, ids: Optional[np.ndarray], tf: TextFrame) -> None:
    """Positions must be numbers: a NaN (a run that blew up) is named with file, frame and line."""
    bad = ~np.all(np.isfinite(pos), axis=1)
    if not bad.any():
        return
    k = int(np.argmax(bad))
    line = tf.header_line + 1 + k if tf.header_line else None
    who = f"particle id {int(ids[k])}" if ids is not None else f"particle {k + 1}"
    raise DumpFormatError(
        f"{int(bad.sum())} of {tf.n} particles have NaN or infinite positions in the frame at "
        f"step {tf.step} (first: {who}, position {pos[k].tolist()}): the run became unstable "
        "before this frame",
        tf.path,
        line,
    )


_STEP_RE = re.compile(r"(\d+)(?!.*\d)")


def step_from_filename(path: PathLike) -> Optional[int]:
    """The last run of digits in a file name (``particles_12000.vtu`` -> 12000), or None."""
    m = _STEP_RE.search(Path(path).name)
    return int(m.group(1)) if m else None


def read_vtu_particles(path: PathLike) -> ParticleFrame:
    """Read a particle ``.vtu`` (points = particle centres) with meshio."""
    import meshio  # imported lazily: only needed for VTK input

    path = Path(path)
    try:
        mesh = meshio.read(str(path))
    except (Exception, SystemExit) as exc:  # meshio raises SystemExit on some legacy files
        raise DumpFormatError(
            f"meshio cannot read this VTK file ({type(exc).__name__}: {exc}); "
            "write particle dumps as .vtu or text",
            path,
        ) from None
    pos = np.asarray(mesh.points, dtype=np.float64)
    if pos.ndim != 2 or pos.shape[1] != 3:
        raise DumpFormatError("points must be 3-D", path)
    n = pos.shape[0]
    data: Dict[str, np.ndarray] = {}
    for name, arr in mesh.point_data.items():
        arr = np.asarray(arr)
        if arr.shape[0] != n:
            raise DumpFormatError(
                f"point array '{name}' has {arr.shape[0]} values for {n} points", path
            )
        if arr.ndim == 2 and arr.shape[1] == 1:
            arr = arr[:, 0]
        if arr.ndim == 2 and arr.shape[1] == 3 and name in ("v", "vel", "velocity"):
            for k, c in enumerate("xyz"):
                data["v" + c] = arr[:, k].astype(np.float64)
        elif arr.ndim == 2 and arr.shape[1] == 3:
            for k in range(3):
                data[f"{name}[{k + 1}]"] = arr[:, k].astype(np.float64)
        elif arr.ndim == 1:
            data[name] = arr.astype(np.float64)
    columns = list(data)
    table = np.column_stack([pos] + [data[c] for c in columns]) if columns else pos
    step = step_from_filename(path)
    tf = TextFrame(
        path=str(path),
        step=-1 if step is None else step,
        columns=["x", "y", "z"] + columns,
        data=table,
        label="ATOMS",
        header_line=None,
    )
    return particle_frame_from_text(tf)


#: the columns the segregation index and the pictures need (any of the position sets)
GEOMETRY_COLUMNS = (
    "id",
    "type",
    "radius",
    "diameter",
    "x",
    "y",
    "z",
    "xu",
    "yu",
    "zu",
    "xs",
    "ys",
    "zs",
)


def iter_particle_frames(
    paths: Sequence[PathLike], columns: Optional[Sequence[str]] = None
) -> Iterator[ParticleFrame]:
    """Frames of all files in order; ``.vtu`` via meshio, anything else as text dump.

    ``columns`` restricts text parsing to these names (e.g. :data:`GEOMETRY_COLUMNS`)."""
    for p in paths:
        if str(p).lower().endswith(".vtu"):
            yield read_vtu_particles(p)
        elif str(p).lower().endswith(".vtk"):
            raise DumpFormatError(
                "legacy .vtk dumps are not supported (meshio cannot read LIGGGHTS' POLYDATA 5.1); "
                "use a .vtu suffix in 'dump custom/vtk' or a text dump",
                p,
            )
        else:
            for tf in iter_text_frames(p, columns=columns):
                if tf.label.split()[0] != "ATOMS":
                    raise DumpFormatError(
                        f"this is a '{tf.label}' dump (dump local?), not a particle dump",
                        p,
                        tf.header_line,
                    )
                yield particle_frame_from_text(tf)
