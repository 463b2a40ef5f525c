"""What a LIGGGHTS log tells about time: time step, rotation period, thermo table, computes.

LIGGGHTS echoes every input command to ``log.liggghts`` after variable substitution, so the log
holds ``timestep 0.0002`` and ``fix ... move/mesh ... rotate origin ... axis ... period 60`` with
numbers. Thermo blocks (a header line starting with ``Step`` followed by numeric rows) are read
too: a column whose name contains ``rev`` gives revolutions, one named ``Time``/``time``/
``v_time``/``v_t`` gives the simulated time.

Time and revolutions of a frame (:class:`TimeAxis`), in order of preference:

- time: ``ITEM: TIME`` in the dump; else ``step * dt`` if ``--dt`` is given; else the thermo
  time column interpolated at the step; else ``step * dt`` with dt from the log;
- revolutions: ``(time - t_start) * rpm / 60`` if ``--rpm`` is given; else the thermo
  revolutions column interpolated at the step; else the same formula with rpm from the log's
  rotation period; ``t_start = start_step * dt`` (``--start-step``, default 0).

Where none of these is available the value is None (an empty CSV field).

The cases (``cases/drum_common.in``) also print ``drum: D = <diameter> m ...``; drumpost takes the
drum radius from that line when ``--radius`` is not given.
"""

from __future__ import annotations

import fnmatch
import re
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Tuple

import numpy as np

from .errors import OptionError, PathLike

__all__ = ["LogInfo", "parse_log", "TimeAxis"]

_NUM = r"([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)"
_TIMESTEP_RE = re.compile(r"^\s*timestep\s+" + _NUM + r"\s*$")
_PERIOD_RE = re.compile(r"^\s*fix\s+\S+\s+\S+\s+move/mesh\b.*\brotate\b.*\bperiod\s+" + _NUM)
_DRUM_RE = re.compile(r"^drum: D = " + _NUM + r" m\b")
_PAIRSTYLE_RE = re.compile(r"^\s*pair_style\s+gran\s+(.*)$")
_PGL_RE = re.compile(r"^\s*compute\s+(\S+)\s+\S+\s+pair/gran/local\b(.*)$")
# the cases print the layout too (cases/include/system.in), for logs without echoed commands
_PGL_PRINT_RE = re.compile(r"^drum: pair dump layout: compute (\S+) keywords(.*)$")
_DUMP_RE = re.compile(r"^\s*dump\s+(\S+)\s+\S+\s+\S+\s+(\d+)\s+(\S+)")
_RESUMED_RE = re.compile(r"^drum: resumed at step (\d+)(?: of (\d+))?")
_NEWRUN_RE = re.compile(r"^drum: new run in .*?(\d+) rotation steps")
_TIME_NAMES = ("time", "v_time", "v_t", "v_simtime", "simtime")


@dataclass
class LogInfo:
    path: Optional[str] = None
    timestep: Optional[float] = None
    rotation_period: Optional[float] = None
    drum_diameter: Optional[float] = None  # from the cases' "drum: D = ... m" print line
    pair_computes: Dict[str, List[str]] = field(default_factory=dict)
    pair_models: Dict[str, str] = field(default_factory=dict)  # pair_style gran keyword -> model
    thermo: Dict[str, np.ndarray] = field(default_factory=dict)
    #: dump ID -> (every N steps, file pattern) of the echoed ``dump`` commands
    dumps: Dict[str, Tuple[int, str]] = field(default_factory=dict)
    #: steps at which appended segments resumed the run ("drum: resumed at step N" lines)
    resumed_at: List[int] = field(default_factory=list)
    #: the rotation's planned length in steps, when the cases print it
    n_rot: Optional[int] = None

    def dump_every(self, path: PathLike) -> Optional[Tuple[str, int]]:
        """(dump ID, every N steps) of the dump command writing ``path`` (by file pattern)."""
        name = Path(path).name
        for did, (every, pattern) in self.dumps.items():
            if fnmatch.fnmatch(name, Path(pattern).name):
                return did, every
        return None

    @property
    def rpm(self) -> Optional[float]:
        if self.rotation_period is None or self.rotation_period == 0:
            return None
        return 60.0 / abs(self.rotation_period)

    def thermo_column(self, kind: str) -> Optional[str]:
        """Name of the thermo column giving 'time' or 'revolutions', if any."""
        for name in self.thermo:
            low = name.lower()
            if kind == "time" and low in _TIME_NAMES:
                return name
            if kind == "revolutions" and "rev" in low:
                return name
        return None


def _thermo_row(line: str, ncol: int) -> Optional[List[float]]:
    vals = line.split()
    if len(vals) != ncol:
        return None
    try:
        return [float(v) for v in vals]
    except ValueError:
        return None


def _parse_thermo(lines: List[str]) -> Dict[str, np.ndarray]:
    """Thermo blocks: a ``Step ...`` header and its numeric rows up to ``Loop time`` (or the next
    header, or the end). Other lines inside a block -- ``fix print`` output such as the cases'
    progress lines, warnings, a row cut short by a killed run -- are skipped."""
    blocks: List[tuple] = []
    names: Optional[List[str]] = None
    rows: List[List[float]] = []
    for line in [*lines, "Loop time"]:
        parts = line.split()
        if parts and (parts[0] == "Step" or line.startswith("Loop time")):
            if names is not None and rows:
                blocks.append((names, np.array(rows)))
            names, rows = (parts if parts[0] == "Step" else None), []
        elif names is not None:
            row = _thermo_row(line, len(names))
            if row is not None:
                rows.append(row)
    if not blocks:
        return {}
    return _merge_blocks(blocks)


def _merge_blocks(blocks: List[tuple]) -> Dict[str, np.ndarray]:
    """One series of thermo rows: a block starting at step s replaces the earlier rows at steps
    >= s. That keeps the last chain after a reset_timestep (the cases reset to 0 when the
    rotation starts; the dumps belong to the rotation), lets the later of two runs win at their
    common boundary step, and lets a resumed segment ("drum: resumed at step N") replace the rows
    its killed predecessor wrote after step N."""
    kept: List[tuple] = []
    for names, rows in blocks:
        s0 = rows[0, names.index("Step")]
        kept = [(n, r[r[:, n.index("Step")] < s0]) for n, r in kept]
        kept = [(n, r) for n, r in kept if r.size]
        kept.append((names, rows))
    common = [n for n in kept[-1][0] if all(n in b[0] for b in kept)]
    return {n: np.concatenate([b[1][:, b[0].index(n)] for b in kept]) for n in common}


def _drum_line(info: LogInfo, line: str) -> None:
    """The cases' ``drum: ...`` print lines: diameter, resumed segments, rotation length, pair
    dump layout."""
    m = _DRUM_RE.match(line)
    if m:
        info.drum_diameter = float(m.group(1))
    m = _RESUMED_RE.match(line)
    if m:
        info.resumed_at.append(int(m.group(1)))
        if m.group(2):
            info.n_rot = int(m.group(2))
    m = _NEWRUN_RE.match(line)
    if m:
        info.n_rot = int(m.group(1))
    m = _PGL_PRINT_RE.match(line)
    if m:
        info.pair_computes.setdefault(m.group(1), m.group(2).split())


def parse_log(path: Optional[PathLike]) -> LogInfo:
    """Read what drumpost needs from a LIGGGHTS log; a missing file gives an empty LogInfo."""
    if path is None or not Path(path).is_file():
        return LogInfo()
    raw = Path(path).read_bytes()
    if raw[:2] == b"\x1f\x8b":
        raw = zlib.decompressobj(wbits=31).decompress(raw)  # keeps what a cut stream holds
    text = raw.decode("utf-8", "replace").splitlines()
    info = LogInfo(path=str(path))
    for line in text:
        line = line.split("#", 1)[0]
        if line.startswith("drum: "):
            _drum_line(info, line)
            continue
        m = _DUMP_RE.match(line)
        if m and "$" not in line:
            info.dumps[m.group(1)] = (int(m.group(2)), m.group(3))
            continue
        m = _TIMESTEP_RE.match(line)
        if m:
            info.timestep = float(m.group(1))
            continue
        m = _PERIOD_RE.match(line)
        if m:
            info.rotation_period = float(m.group(1))
            continue
        m = _PAIRSTYLE_RE.match(line)
        if m and "$" not in line:
            tok = m.group(1).split()
            info.pair_models = {
                tok[i]: tok[i + 1]
                for i in range(len(tok) - 1)
                if tok[i] in ("model", "tangential", "cohesion", "rolling_friction", "surface")
            }
            continue
        m = _PGL_RE.match(line)
        if m:
            info.pair_computes[m.group(1)] = m.group(2).split()
    info.thermo = _parse_thermo(text)
    return info


@dataclass
class TimeAxis:
    """Maps a frame's step (and dump time, if any) to time (s) and revolutions."""

    dt: Optional[float] = None
    rpm: Optional[float] = None
    start_step: int = 0
    log: LogInfo = field(default_factory=LogInfo)
    explicit_dt: bool = False  # dt given by the user: time = step * dt, thermo ignored
    explicit_rpm: bool = False  # rpm given by the user: revolutions from it, thermo ignored

    def __post_init__(self) -> None:
        if self.dt is not None and not self.dt > 0:
            raise OptionError(f"--dt must be a positive time step in s, got {self.dt!r}")
        if self.rpm is not None and not self.rpm > 0:
            raise OptionError(f"--rpm must be a positive rotation rate, got {self.rpm!r}")

    @classmethod
    def build(
        cls, dt: Optional[float], rpm: Optional[float], start_step: int, log: LogInfo
    ) -> TimeAxis:
        return cls(
            dt=dt if dt is not None else log.timestep,
            rpm=rpm if rpm is not None else log.rpm,
            start_step=start_step,
            log=log,
            explicit_dt=dt is not None,
            explicit_rpm=rpm is not None,
        )

    def _thermo_interp(self, kind: str, step: int) -> Optional[float]:
        name = self.log.thermo_column(kind)
        if name is None:
            return None
        steps = self.log.thermo["Step"]
        if step < steps[0] or step > steps[-1]:
            return None
        return float(np.interp(step, steps, self.log.thermo[name]))

    def time(self, step: int, dump_time: Optional[float] = None) -> Optional[float]:
        if dump_time is not None:
            return dump_time
        t = None if self.explicit_dt else self._thermo_interp("time", step)
        if t is not None:
            return t
        if self.dt is not None and step >= 0:
            return step * self.dt
        return None

    def revolutions(self, step: int, time: Optional[float]) -> Optional[float]:
        r = None if self.explicit_rpm else self._thermo_interp("revolutions", step)
        if r is not None:
            return r
        if time is None or self.rpm is None:
            return None
        t0 = self.start_step * self.dt if self.dt is not None else 0.0
        return (time - t0) * self.rpm / 60.0
