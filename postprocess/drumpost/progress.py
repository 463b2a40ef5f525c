"""Progress of long phases (reading frames, drawing pictures) on stderr.

On a terminal: a tqdm bar. Otherwise (output redirected into a log file): plain lines
``drumpost: <what>: 12/40 frames (30 %), 2.1 frames/s, ETA 13 s``, the first after
:data:`FIRST_AFTER` seconds and then every :data:`EVERY` seconds, and a last line with the total
when any was printed, so a phase that takes less than a few seconds prints nothing.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Iterator, Optional, Sequence, TextIO, Tuple

from .errors import PathLike

__all__ = ["EVERY", "FIRST_AFTER", "Progress", "frames_with_progress"]

FIRST_AFTER = 3.0  # s before the first line: short phases stay quiet
EVERY = 10.0  # s between lines


def _duration(s: float) -> str:
    s = int(round(s))
    if s < 60:
        return f"{s} s"
    if s < 3600:
        return f"{s // 60} min {s % 60:02d} s"
    return f"{s // 3600} h {s % 3600 // 60:02d} min"


class Progress:
    """``with Progress(total, "what", "frames") as p: ... p.update()``; ``total`` may be None."""

    def __init__(
        self,
        total: Optional[int],
        what: str,
        unit: str = "frames",
        enabled: bool = True,
        stream: Optional[TextIO] = None,
        clock=time.monotonic,
    ):
        self.total, self.what, self.unit = total, what, unit
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.clock = clock
        self.done = 0
        self.start = clock()
        self.next_line = self.start + FIRST_AFTER
        self.printed = False
        self.bar = None
        if enabled and getattr(self.stream, "isatty", lambda: False)():
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc=what, unit=unit.rstrip("s") or unit, file=self.stream)

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def line(self) -> str:
        el = self.clock() - self.start
        rate = self.done / el if el > 0 else 0.0
        text = f"drumpost: {self.what}: {self.done}"
        if self.total:
            text += f"/{self.total} {self.unit} ({100 * self.done / self.total:.0f} %)"
        else:
            text += f" {self.unit}"
        text += f", {rate:.3g} {self.unit}/s"
        if self.total and rate > 0 and self.done < self.total:
            text += f", ETA {_duration((self.total - self.done) / rate)}"
        return text

    def update(self, n: int = 1) -> None:
        self.done += n
        if not self.enabled:
            return
        if self.bar is not None:
            self.bar.update(n)
            return
        now = self.clock()
        if now >= self.next_line:
            print(self.line(), file=self.stream, flush=True)
            self.printed = True
            self.next_line = now + EVERY

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None
        elif self.enabled and self.printed:
            el = self.clock() - self.start
            print(
                f"drumpost: {self.what}: {self.done} {self.unit} in {_duration(el)}",
                file=self.stream,
                flush=True,
            )
            self.printed = False


def frames_with_progress(
    paths: Sequence[PathLike],
    what: str,
    progress: bool = True,
    columns: Optional[Sequence[str]] = None,
) -> Iterator[Tuple[Path, object]]:
    """(file, particle frame) of all files in order, with progress counted in files (several
    files) or frames (one multi-frame file)."""
    from .particles import GEOMETRY_COLUMNS, iter_particle_frames

    cols = GEOMETRY_COLUMNS if columns is None else columns
    many = len(paths) > 1
    with Progress(
        len(paths) if many else None, what, "files" if many else "frames", enabled=progress
    ) as bar:
        for p in paths:
            for fr in iter_particle_frames([p], columns=cols):
                yield Path(p), fr
                if not many:
                    bar.update()
            if many:
                bar.update()
