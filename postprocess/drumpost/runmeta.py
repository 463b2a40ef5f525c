"""What a run says about itself, checked against its frames: ``run.params``, the output schedule
and the drum radius.

``run.params`` (written by the cases into every run folder): one ``name value`` pair per line
(``case``, ``preset``, ``D``, ``dt``, ``n_out``, ``n_rot``, ``period``, ``revolutions`` ...);
``#`` starts a comment.

Output schedule: the cases write particle and pair dumps at the steps that are multiples of
``n_out``, from 0 (start of the rotation) to ``n_rot``. It comes from ``run.params`` (``n_out``,
``n_rot``) and from the log (the echoed ``dump ... custom N file`` command, the cases' ``drum:
new run ... N rotation steps`` line); a frame off that schedule (a dump of another run left in the
folder) is an error naming the file, and so is a log whose time step differs from run.params'.

Drum radius, in order: ``--radius``; the log's ``drum: D = ... m`` line; ``D`` in run.params;
else inferred from the particles (the largest distance of a particle's surface from the drum
axis in the first frame: the bed at rest touches the wall) with a warning that says so.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Optional, Sequence, Tuple

import numpy as np

from .errors import DrumpostError, OptionError, PathLike
from .geometry import DrumGeometry
from .runinfo import LogInfo

__all__ = [
    "PARAMS_FILE",
    "OutputSchedule",
    "output_schedule",
    "read_params",
    "resolve_radius",
]

PARAMS_FILE = "run.params"


class RunInfoWarning(UserWarning):
    """Something about the run was inferred instead of read; the message says what and how."""


def read_params(folder: Optional[PathLike]) -> Dict[str, str]:
    """``name value`` lines of ``folder/run.params``; {} when there is none."""
    if folder is None:
        return {}
    p = Path(folder) / PARAMS_FILE
    if not p.is_file():
        return {}
    out: Dict[str, str] = {}
    for k, line in enumerate(p.read_text().splitlines(), start=1):
        parts = line.split("#", 1)[0].split()
        if not parts:
            continue
        if len(parts) < 2:
            raise DrumpostError(f"{p}:{k}: expected 'name value', found {line.strip()!r}")
        out[parts[0]] = " ".join(parts[1:])
    return out


def _param_float(params: Dict[str, str], name: str, where: str) -> Optional[float]:
    if name not in params:
        return None
    try:
        return float(params[name])
    except ValueError:
        raise DrumpostError(f"{where}: {name} = {params[name]!r} is not a number") from None


@dataclass(frozen=True)
class OutputSchedule:
    """Frames at the steps ``0, every, 2 every, ...`` up to ``end`` (None: open)."""

    every: int
    end: Optional[int] = None
    dt: Optional[float] = None
    source: str = ""

    def describe(self) -> str:
        span = f"from 0 to {self.end}" if self.end is not None else "from 0"
        dt = f", dt = {self.dt:g} s" if self.dt else ""
        return f"every {self.every} steps {span}{dt} ({self.source})"

    def check(self, step: int, path: PathLike, dump_time: Optional[float] = None) -> None:
        """Raise DrumpostError if a frame at ``step`` (from ``path``) is not of this run."""
        if step < 0 or step % self.every or (self.end is not None and step > self.end):
            raise DrumpostError(
                f"{path}: a frame at step {step} does not belong to this run, which writes "
                f"frames {self.describe()}; a dump of another run? Move it out of the folder"
            )


def _check_dt(log: LogInfo, params: Dict[str, str], where: str) -> Optional[float]:
    dt = _param_float(params, "dt", where)
    if (
        dt is not None
        and log.timestep is not None
        and not math.isclose(dt, log.timestep, rel_tol=1e-9)
    ):
        raise DrumpostError(
            f"{where} gives dt = {dt:g} s but the log {log.path} ran with timestep "
            f"{log.timestep:g} s: the log and run.params belong to different runs"
        )
    return dt if dt is not None else log.timestep


def output_schedule(
    log: LogInfo, params: Dict[str, str], particles: Sequence[PathLike], folder: Optional[Path]
) -> Optional[OutputSchedule]:
    """The particle dumps' schedule from run.params and the log; None when neither tells."""
    where = f"{folder / PARAMS_FILE}" if folder is not None else PARAMS_FILE
    dt = _check_dt(log, params, where)
    n_out = _param_float(params, "n_out", where)
    n_rot = _param_float(params, "n_rot", where)
    from_log = log.dump_every(particles[0]) if particles else None
    if n_out is not None and from_log is not None and int(n_out) != from_log[1]:
        raise DrumpostError(
            f"{where} gives n_out = {int(n_out)} but the log's dump {from_log[0]} writes every "
            f"{from_log[1]} steps: the log and run.params belong to different runs"
        )
    every = int(n_out) if n_out is not None else (from_log[1] if from_log else None)
    if not every:
        return None
    end = int(n_rot) if n_rot is not None else log.n_rot
    src = [s for s, ok in ((PARAMS_FILE, n_out is not None), ("log", from_log)) if ok]
    return OutputSchedule(every=every, end=end, dt=dt, source=" and ".join(src))


def _radius_from_particles(frame, geometry: DrumGeometry) -> float:
    xz = geometry.project(frame.pos)
    r = frame.radius if frame.radius is not None else np.zeros(frame.n)
    return float(np.max(np.hypot(xz[:, 0], xz[:, 1]) + r))


def resolve_radius(
    explicit: Optional[float],
    log: LogInfo,
    params: Dict[str, str],
    particles: Sequence[PathLike],
    geometry: DrumGeometry,
) -> Tuple[float, str]:
    """The drum radius (m) by the rule in the module docstring, and where it comes from."""
    if explicit is not None:
        return explicit, "--radius"
    d = _param_float(params, "D", PARAMS_FILE)
    if log.drum_diameter and not (d and math.isclose(d, log.drum_diameter)):
        return log.drum_diameter / 2, "log"
    if d:
        return d / 2, PARAMS_FILE
    from .particles import GEOMETRY_COLUMNS, iter_particle_frames

    frames = iter_particle_frames(list(particles), columns=GEOMETRY_COLUMNS)
    frame = next((f for f in frames if f.n), None)  # the first frame holding particles
    if frame is None:
        raise OptionError(
            "the drum radius is unknown: no log with the cases' 'drum: D = ... m' line, no "
            "run.params with D, and no particles to infer it from; give --radius M"
        )
    R = _radius_from_particles(frame, geometry)
    warnings.warn(
        f"drum radius not in a log or run.params: inferred {R * 1e3:.4g} mm from the particles "
        f"of {frame.source} (farthest particle surface from the axis at "
        f"{geometry.plane_names[0]},{geometry.plane_names[1]} = {geometry.centre[0]:g},"
        f"{geometry.centre[1]:g} m); give --radius M to set it",
        RunInfoWarning,
        stacklevel=2,
    )
    return R, "inferred from the particles"


def run_log(log_path: Optional[PathLike], folder: Optional[PathLike]):
    """The run's LogInfo and run.params, checked against each other; what the log lacks (dt,
    rotation period, drum diameter, rotation length) is taken from run.params."""
    from .runinfo import parse_log

    log = parse_log(log_path)
    params = read_params(folder)
    where = str(Path(folder) / PARAMS_FILE) if folder is not None else PARAMS_FILE
    _check_dt(log, params, where)
    if log.timestep is None:
        log.timestep = _param_float(params, "dt", where)
    if log.rotation_period is None:
        log.rotation_period = _param_float(params, "period", where)
    d = _param_float(params, "D", where)
    if d is not None and log.drum_diameter is not None and not math.isclose(d, log.drum_diameter):
        raise DrumpostError(
            f"{where} gives D = {d:g} m but the log {log.path} prints D = {log.drum_diameter:g} "
            "m: the log and run.params belong to different runs"
        )
    if log.drum_diameter is None:
        log.drum_diameter = d
    if log.n_rot is None and "n_rot" in params:
        log.n_rot = int(_param_float(params, "n_rot", where))
    return log, params
