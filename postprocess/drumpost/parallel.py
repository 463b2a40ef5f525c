"""S of every frame of many dump files, read by several worker processes.

Reading a frame (gzip decompression and number parsing) is most of the cost of S(t) and
does not depend on the other frames, so the files are shared out to worker processes and the
results come back in file order. ``DRUMPOST_JOBS`` sets the number of workers (1: none);
default: one per core, at most 8, when there are at least 8 files. A file whose reading gives
a warning or an error in a worker is read again in the calling process, so that the warning
or the error is the one reading it without workers gives.
"""

from __future__ import annotations

import os
import warnings
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from pathlib import Path
from typing import Callable, Iterator, List, Optional, Sequence, Tuple

from .errors import OptionError, PathLike
from .progress import Progress, frames_with_progress

__all__ = ["frame_values", "jobs", "s_columns"]

Values = Tuple[int, Optional[float], Optional[float]]  # step, dump time, S


def jobs(n_files: int) -> int:
    """Worker processes for n_files files: DRUMPOST_JOBS, else one per core (at most 8) for 8
    or more files, else 1 (read in this process)."""
    env = os.environ.get("DRUMPOST_JOBS", "").strip()
    if env:
        if not env.isdigit() or int(env) < 1:
            raise OptionError(f"DRUMPOST_JOBS = {env!r}: must be a whole number >= 1")
        return int(env)
    return min(8, os.cpu_count() or 1) if n_files >= 8 else 1


def s_columns(species) -> Tuple[str, ...]:
    """The dump columns S needs: ids (named in errors), positions, sizes, and the types when
    the species are told apart by type or sized by --type-radius (the other columns are not
    read)."""
    from .particles import GEOMETRY_COLUMNS

    need_types = species.by == "type" or species.type_radius is not None
    return tuple(c for c in GEOMETRY_COLUMNS if c != "type" or need_types)


def _s(frame, spec) -> Optional[float]:
    from .segregation import segregation_of_frame

    # an empty frame (dump written before the particles exist) has no S
    return segregation_of_frame(frame, *spec).index() if frame.n else None


def _file_values(task) -> Optional[List[Values]]:
    """Worker: the values of every frame of one file, None on any warning or error."""
    from .particles import iter_particle_frames

    path, spec = task
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            out = [
                (fr.step, fr.time, _s(fr, spec))
                for fr in iter_particle_frames([path], columns=s_columns(spec[0]))
            ]
        except Exception:  # noqa: BLE001 (raised again by the caller's own reading)
            return None
    return None if caught else out


def frame_values(
    paths: Sequence[PathLike], what: str, progress: bool, spec: tuple
) -> Iterator[Tuple[Path, int, Optional[float], Callable[[], Optional[float]]]]:
    """(file, step, dump time, S()) of every frame of the files in order; ``spec`` = (species,
    geometry, cell, origin) of :func:`~drumpost.segregation.segregation_of_frame`. S is a
    function, called after the caller's checks of step and time, as without workers."""
    n = jobs(len(paths)) if len(paths) > 1 else 1
    if n == 1:
        for p, fr in frames_with_progress(paths, what, progress, s_columns(spec[0])):
            yield p, fr.step, fr.time, partial(_s, fr, spec)
        return
    pool = ProcessPoolExecutor(n)
    try:
        with Progress(len(paths), what, "files", enabled=progress) as bar:
            done = pool.map(_file_values, [(str(p), spec) for p in paths])
            for p, values in zip(paths, done):
                if values is None:  # again here: the same warning or error as without workers
                    for q, fr in frames_with_progress([p], what, False, s_columns(spec[0])):
                        yield q, fr.step, fr.time, partial(_s, fr, spec)
                else:
                    for step, t, S in values:
                        yield Path(p), step, t, partial(_value, S)
                bar.update()
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _value(S: Optional[float]) -> Optional[float]:
    return S
