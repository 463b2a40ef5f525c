"""Pair (contact / bridge) frames from ``dump local`` of ``compute pair/gran/local``.

``compute pair/gran/local`` writes its values in a fixed order, whatever order the keywords are
given in (LIGGGHTS 3.8.0 ``compute_pair_gran_local.cpp``, ``add_pair``)::

    pos(6) vel(6) id(3) force(3) force_normal(3) force_tangential(3) torque(3) torque_normal(3)
    torque_tangential(3) history(n) contactArea(1) delta(1) contactPoint(3) ms_id(2)  heatFlux(1)

(heatFlux is always the last value). Without keywords the compute stores
``pos vel id force torque history contactArea``. A ``dump local`` header only says ``c_ID[k]``, so
the meaning of column k comes from the keyword list, which drumpost takes from (in order):
``--pair-layout`` on the command line, the ``compute ... pair/gran/local ...`` line echoed in the
run's log, the cases' ``drum: pair dump layout: compute ID keywords ...`` print line in the log
(runs without echoed commands), or the default :data:`DEFAULT_LAYOUT` (the cases' dry choice,
see docs/postprocessing.md).
The number of history values is what is left over.

Names given to the values (used everywhere in drumpost)::

    pos               x1 y1 z1 x2 y2 z2      (centres of particle 1 and 2, m)
    vel               vx1 vy1 vz1 vx2 vy2 vz2
    id                id1 id2 periodic
    force             fx fy fz               (total pair force on particle 1, N)
    force_normal      fnx fny fnz
    force_tangential  ftx fty ftz
    torque            tqx tqy tqz
    torque_normal     tqnx tqny tqnz
    torque_tangential tqtx tqty tqtz
    history           hist1 ... histn        (or names from --history-names)
    contactArea       area
    delta             delta                  (r1 + r2 - distance: > 0 overlap, < 0 gap)
    contactPoint      cpx cpy cpz
    ms_id             msid1 msid2
    heatFlux          heatflux

Header names that already are these names (a file written by another tool) are used as they are.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Dict, Iterator, List, Optional, Sequence, Tuple

import numpy as np

from .dumpio import TextFrame, iter_text_frames
from .errors import DumpFormatError, MissingColumnError, OptionError, PathLike
from .particles import step_from_filename

__all__ = [
    "PairLayout",
    "PairFrame",
    "DEFAULT_LAYOUT",
    "pair_frame_from_text",
    "history_names_for",
    "iter_pair_frames",
    "read_vtu_pairs",
]

_KEYWORDS: Tuple[Tuple[str, Tuple[str, ...]], ...] = (
    ("pos", ("x1", "y1", "z1", "x2", "y2", "z2")),
    ("vel", ("vx1", "vy1", "vz1", "vx2", "vy2", "vz2")),
    ("id", ("id1", "id2", "periodic")),
    ("force", ("fx", "fy", "fz")),
    ("force_normal", ("fnx", "fny", "fnz")),
    ("force_tangential", ("ftx", "fty", "ftz")),
    ("torque", ("tqx", "tqy", "tqz")),
    ("torque_normal", ("tqnx", "tqny", "tqnz")),
    ("torque_tangential", ("tqtx", "tqty", "tqtz")),
    ("history", ()),
    ("contactArea", ("area",)),
    ("delta", ("delta",)),
    ("contactPoint", ("cpx", "cpy", "cpz")),
    ("ms_id", ("msid1", "msid2")),
    ("heatFlux", ("heatflux",)),
)
_KNOWN = {k for k, _ in _KEYWORDS}
_ALL_NAMES = {n for _, names in _KEYWORDS for n in names}
LIGGGHTS_DEFAULT = ("pos", "vel", "id", "force", "torque", "history", "contactArea")
#: keywords the cases use for their pair dumps (documented in docs/postprocessing.md)
DEFAULT_LAYOUT = ("pos", "id", "force", "force_normal", "force_tangential", "delta")
# History values each model registers (LIGGGHTS order: surface, normal, cohesion, tangential,
# rolling); from the pack's adapters in contact_models/liggghts/detail and LIGGGHTS 3.8.0
# tangential_model_history.h (tests/python/test_drumpost_history_names.py checks them against the
# adapters). Used only when the count matches the dump.
_MODEL_HISTORY = {
    ("model", "lsd"): (),
    ("model", "hooke"): (),
    ("model", "hooke/stiffness"): (),
    ("tangential", "lsd"): (
        "lsd_xi_x",
        "lsd_xi_y",
        "lsd_xi_z",
        "lsd_xi_step",
        "lsd_gammat",
        "lsd_gamman",
    ),
    ("tangential", "history"): ("shearx", "sheary", "shearz"),
    ("tangential", "no_history"): (),
    ("cohesion", "liquid_bridge"): (
        "lb_state",
        "lb_beta",
        "lb_slope",
        "lb_volume",
        "lb_drupt",
        "lb_fstatic",
        "lb_fviscous",
        "lb_step",
        "lb_gap",
        "lb_rho2",
        "lb_invmass",
    ),
    ("cohesion", "off"): (),
    ("rolling_friction", "lsd"): (
        "lsd_roll_x",
        "lsd_roll_y",
        "lsd_roll_z",
        "lsd_twist",
        "lsd_roll_step",
        "lsd_roll_reff",
        "lsd_roll_sqrtj",
        "lsd_roll_invr2",
    ),
    ("rolling_friction", "off"): (),
    ("surface", "default"): (),
}
_ORDER = ("surface", "model", "cohesion", "tangential", "rolling_friction")
_DEFAULTS = {"surface": "default", "cohesion": "off", "rolling_friction": "off"}


def history_names_for(models: Dict[str, str]) -> Optional[Tuple[str, ...]]:
    """History value names of a ``pair_style gran`` model set, or None if a model is unknown."""
    if not models:
        return None
    out: List[str] = []
    for key in _ORDER:
        name = models.get(key, _DEFAULTS.get(key))
        if name is None or (key, name) not in _MODEL_HISTORY:
            return None
        out.extend(_MODEL_HISTORY[(key, name)])
    return tuple(out)


_CREF = re.compile(r"^c_([^\[\]]+)\[(\d+)\]$")


@dataclass(frozen=True)
class PairLayout:
    """Keyword set of a ``compute pair/gran/local`` and the names of its history values."""

    keywords: Tuple[str, ...] = DEFAULT_LAYOUT
    history_names: Tuple[str, ...] = ()

    def __post_init__(self) -> None:
        bad = [k for k in self.keywords if k not in _KNOWN]
        if bad:
            raise OptionError(
                f"unknown compute pair/gran/local keyword(s) {bad}; allowed: "
                f"{', '.join(k for k, _ in _KEYWORDS)}"
            )
        if self.history_names and "history" not in self.keywords:
            raise OptionError("history names were given but the layout has no 'history' keyword")

    @classmethod
    def parse(cls, text: Optional[str], history_names: Optional[str] = None) -> PairLayout:
        """From ``"pos id force history delta"`` (spaces or commas) and ``"a,b,c"``."""
        kws = tuple(t for t in re.split(r"[\s,]+", text.strip()) if t) if text else DEFAULT_LAYOUT
        kws = tuple(k for k in kws if k != "verbose")
        if not kws:
            kws = LIGGGHTS_DEFAULT
        hn = (
            tuple(t for t in re.split(r"[\s,]+", history_names.strip()) if t)
            if history_names
            else ()
        )
        return cls(keywords=kws, history_names=hn)

    def names(self, total: int, where: str = "") -> List[str]:
        """Value names for a compute with ``total`` columns (history fills the remainder)."""
        fixed = sum(len(names) for k, names in _KEYWORDS if k in self.keywords)
        n_hist = total - fixed if "history" in self.keywords else 0
        if n_hist < 0 or ("history" not in self.keywords and total != fixed):
            raise DumpFormatError(
                f"{where}the pair/gran/local layout [{' '.join(self.keywords)}] has {fixed} fixed "
                f"values, but the dump refers to {total}; pass the compute's keywords with "
                "--pair-layout"
            )
        if self.history_names and len(self.history_names) != n_hist:
            raise OptionError(
                f"{len(self.history_names)} history names given, but the dump has "
                f"{n_hist} history values"
            )
        out: List[str] = []
        for k, names in _KEYWORDS:
            if k not in self.keywords:
                continue
            if k == "history":
                out.extend(self.history_names or [f"hist{i + 1}" for i in range(n_hist)])
            else:
                out.extend(names)
        return out


@dataclass
class PairFrame:
    """Named per-pair arrays of one frame."""

    step: int
    values: Dict[str, np.ndarray]
    n: int
    time: Optional[float] = None
    source: str = ""
    header_line: Optional[int] = None

    def has(self, *names: str) -> bool:
        return all(n in self.values for n in names)

    def vec(self, a: str, b: str, c: str) -> np.ndarray:
        return np.column_stack([self.values[a], self.values[b], self.values[c]])

    def require(self, names: Sequence[str], purpose: str) -> None:
        missing = [n for n in names if n not in self.values]
        if missing:
            raise MissingColumnError(
                f"{purpose} needs pair values {missing}; the pair dump provides "
                f"[{' '.join(self.values)}] (check --pair-layout)",
                self.source,
                self.header_line,
            )


def pair_frame_from_text(
    tf: TextFrame,
    layout: Optional[PairLayout] = None,
    log_computes: Optional[Dict[str, List[str]]] = None,
    default_history: Optional[Sequence[str]] = None,
) -> PairFrame:
    """Give the columns of a ``dump local`` frame their pair/gran/local meaning.

    ``default_history``: history names to use when the layout names none and their number
    matches (e.g. from :func:`history_names_for` of the log's pair_style)."""
    values: Dict[str, np.ndarray] = {}
    crefs: Dict[str, List[Tuple[int, int]]] = {}
    for i, name in enumerate(tf.columns):
        m = _CREF.match(name)
        if m:
            crefs.setdefault(m.group(1), []).append((int(m.group(2)), i))
        else:
            values[name] = tf.data[:, i]
    where = f"{tf.path}:{tf.header_line}: "
    for cid, refs in crefs.items():
        lay = layout
        if lay is None:
            kws = (log_computes or {}).get(cid)
            lay = PairLayout.parse(" ".join(kws)) if kws is not None else PairLayout()
        total = max(k for k, _ in refs)
        if "history" in lay.keywords:
            ks = sorted(k for k, _ in refs)
            order = [kk for kk, _ in _KEYWORDS]
            after = [k for k in lay.keywords if order.index(k) > order.index("history")]
            if ks != list(range(1, total + 1)) and after:
                raise DumpFormatError(
                    f"{where}the dump lists only some columns of compute {cid}; the number of "
                    "history values cannot be inferred, dump all of c_" + cid + "[*]"
                )
        if default_history and not lay.history_names and "history" in lay.keywords:
            hist = tuple(default_history)
            n_hist = total - sum(len(nm) for k, nm in _KEYWORDS if k in lay.keywords)
            if not after and 0 <= n_hist < len(hist):
                hist = hist[:n_hist]  # the dump lists a leading part of the history block
            try:
                names = replace(lay, history_names=hist).names(total, where)
            except OptionError:  # count differs: keep generic names
                names = lay.names(total, where)
        else:
            names = lay.names(total, where)
        for k, i in refs:
            values[names[k - 1]] = tf.data[:, i]
    values, n = _without_duplicate_pairs(values, tf.n)
    return PairFrame(
        step=tf.step, values=values, n=n, time=tf.time, source=tf.path, header_line=tf.header_line
    )


def _without_duplicate_pairs(
    values: Dict[str, np.ndarray], n: int
) -> Tuple[Dict[str, np.ndarray], int]:
    """Under MPI a pair whose particles live on two ranks is written by both: keep one row per
    unordered (id1, id2)."""
    if n == 0 or "id1" not in values or "id2" not in values:
        return values, n
    a, b = values["id1"].astype(np.int64), values["id2"].astype(np.int64)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    key = lo * (int(hi.max()) + 1) + hi
    _, keep = np.unique(key, return_index=True)
    if keep.size == n:
        return values, n
    keep.sort()
    return {k: v[keep] for k, v in values.items()}, int(keep.size)


def read_vtu_pairs(path: PathLike) -> PairFrame:
    """Pairs from a ``dump local/gran/vtk`` style ``.vtu``: line cells between particle centres.

    Cell arrays keep their names; 3-component arrays named ``force`` become ``fx fy fz``, others
    ``name[1..3]``. A file with no contacts gives an empty frame (meshio cannot read it).
    """
    import meshio

    path = Path(path)
    step = step_from_filename(path)
    step = -1 if step is None else step
    try:
        mesh = meshio.read(str(path))
    except IndexError:
        return PairFrame(step=step, values={}, n=0, source=str(path))
    except (Exception, SystemExit) as exc:
        raise DumpFormatError(
            f"meshio cannot read this file ({type(exc).__name__}: {exc})", path
        ) from None
    lines = [(k, c.data) for k, c in enumerate(mesh.cells) if c.type == "line"]
    if not lines:
        return PairFrame(step=step, values={}, n=0, source=str(path))
    blk, conn = lines[0]
    pts = np.asarray(mesh.points, dtype=np.float64)
    values: Dict[str, np.ndarray] = {}
    for j, c in enumerate("xyz"):
        values[f"{c}1"] = pts[conn[:, 0], j]
        values[f"{c}2"] = pts[conn[:, 1], j]
    for name, arrs in mesh.cell_data.items():
        arr = np.asarray(arrs[blk], dtype=np.float64)
        if arr.ndim == 2 and arr.shape[1] == 1:
            arr = arr[:, 0]
        if arr.ndim == 1:
            values[name] = arr
        elif arr.ndim == 2 and arr.shape[1] == 3:
            base = {"force": "f", "force_normal": "fn", "force_tangential": "ft"}.get(name)
            for j, c in enumerate("xyz"):
                values[f"{base}{c}" if base else f"{name}[{j + 1}]"] = arr[:, j]
    return PairFrame(step=step, values=values, n=int(conn.shape[0]), source=str(path))


def iter_pair_frames(
    paths: Sequence[PathLike],
    layout: Optional[PairLayout] = None,
    log_computes: Optional[Dict[str, List[str]]] = None,
    default_history: Optional[Sequence[str]] = None,
) -> Iterator[PairFrame]:
    for p in paths:
        if str(p).lower().endswith(".vtu"):
            yield read_vtu_pairs(p)
            continue
        for tf in iter_text_frames(p):
            if tf.label.split()[0] == "ATOMS":
                raise DumpFormatError(
                    "this is a particle dump (ITEM: ATOMS), not a pair dump", p, tf.header_line
                )
            yield pair_frame_from_text(tf, layout, log_computes, default_history)
