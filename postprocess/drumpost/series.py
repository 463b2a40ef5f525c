"""S(t) of a run: one row per particle frame (step, time, revolutions, S)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .errors import DrumpostError, PathLike
from .geometry import DrumGeometry
from .outputs import read_csv
from .parallel import frame_values
from .runinfo import TimeAxis
from .runmeta import OutputSchedule
from .species import SpeciesSpec

__all__ = ["Series", "segregation_series", "series_from_csv", "CSV_COLUMNS"]

CSV_COLUMNS = ("step", "time", "revolutions", "S")


@dataclass
class Series:
    label: str
    rows: List[Dict[str, object]] = field(default_factory=list)

    def array(self, key: str) -> np.ndarray:
        return np.array(
            [np.nan if r.get(key) in (None, "") else float(r[key]) for r in self.rows], dtype=float
        )

    def x(self) -> Tuple[np.ndarray, str]:
        """Revolutions if all known, else time (s), else step."""
        for key, lab in (("revolutions", "revolutions"), ("time", "time (s)"), ("step", "step")):
            a = self.array(key)
            if a.size and np.all(np.isfinite(a)):
                return a, lab
        return self.array("step"), "step"


def segregation_series(
    paths: Sequence[PathLike],
    label: str = "run",
    species: SpeciesSpec = SpeciesSpec(),
    geometry: DrumGeometry = DrumGeometry(),
    cell: float = 0.02,
    origin: Tuple[float, float] = (0.0, 0.0),
    time_axis: Optional[TimeAxis] = None,
    progress: bool = True,
    schedule: Optional[OutputSchedule] = None,
) -> Series:
    """Segregation index of every frame of the given dump files, one row per step.

    ``schedule``: the run's output schedule; a frame off it is an error naming the file."""
    if not paths:
        raise DrumpostError("no particle dump files given")
    ta = time_axis or TimeAxis()
    rows: Dict[int, Dict[str, object]] = {}
    spec = (species, geometry, cell, origin)
    for p, step, dump_time, S in frame_values(paths, f"S(t) {label}", progress, spec):
        if schedule is not None:
            schedule.check(step, p, dump_time)
        t = ta.time(step, dump_time)
        # a step read twice (a resumed run's appended frames): the later one wins
        rows[step] = {"step": step, "time": t, "revolutions": ta.revolutions(step, t), "S": S()}
    return Series(label=label, rows=[rows[s] for s in sorted(rows)])


def series_from_csv(path: PathLike, label: Optional[str] = None) -> Series:
    rows = read_csv(path)
    if rows and "S" not in rows[0]:
        raise DrumpostError(
            f"{path}: a segregation CSV needs the column 'S' (columns {', '.join(CSV_COLUMNS)})"
        )
    return Series(label=label or Path(path).stem, rows=rows)
