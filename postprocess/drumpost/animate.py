"""Animation of a run's cross-section (GIF through pillow; MP4 when ffmpeg is installed)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional, Sequence

from matplotlib import animation
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .errors import OptionError, PathLike
from .geometry import DrumGeometry
from .particles import GEOMETRY_COLUMNS, iter_particle_frames
from .plots import draw_drum, draw_particles
from .progress import Progress
from .runinfo import TimeAxis
from .segregation import segregation_of_frame
from .species import SpeciesSpec

__all__ = ["make_animation"]


def make_animation(
    paths: Sequence[PathLike],
    out: PathLike,
    species: SpeciesSpec = SpeciesSpec(),
    geometry: DrumGeometry = DrumGeometry(),
    time_axis: Optional[TimeAxis] = None,
    fps: float = 5.0,
    every: int = 1,
    dpi: int = 80,
    title: str = "",
    cell: float = 0.02,
    progress: bool = True,
) -> int:
    """Write one picture per frame (every ``every``-th) to ``out``; returns the frame count.

    Frames are drawn and written one at a time, so memory does not grow with the run length.
    """
    out = Path(out)
    if every < 1:
        raise OptionError(f"--every must be >= 1, got {every}")
    if not fps > 0:
        raise OptionError(f"--fps must be > 0, got {fps}")
    suffix = out.suffix.lower()
    if suffix == ".gif":
        writer = animation.PillowWriter(fps=fps)
    elif suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise OptionError("MP4 needs ffmpeg on PATH; write a .gif instead (pillow)")
        writer = animation.FFMpegWriter(fps=fps)
    else:
        raise OptionError(f"animation file must end in .gif or .mp4, got {out.name!r}")
    ta = time_axis or TimeAxis()
    fig = Figure(figsize=(6, 6))
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    count = 0
    bar = Progress(None, f"animation {out.name}", "frames", enabled=progress)
    with writer.saving(fig, str(out), dpi=dpi):
        for k, fr in enumerate(iter_particle_frames(paths, columns=GEOMETRY_COLUMNS)):
            if k % every:
                continue
            ax.clear()
            draw_particles(ax, fr, species, geometry)
            draw_drum(ax, geometry)
            t = ta.time(fr.step, fr.time)
            rev = ta.revolutions(fr.step, t)
            S = segregation_of_frame(fr, species, geometry, cell).index()
            when = f"t = {t:.1f} s" if t is not None else f"step {fr.step}"
            if rev is not None:
                when += f", {rev:.2f} rev"
            ax.set_title(f"{title}  {when}, S = {S:.3f}".strip())
            writer.grab_frame()
            count += 1
            bar.update()
    bar.close()
    if count == 0:
        out.unlink(missing_ok=True)
        raise OptionError("no frames to animate")
    return count
