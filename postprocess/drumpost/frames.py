"""Particle frames of a run picked by step: the frames a picture or a statistic needs, read
without parsing the others."""

from __future__ import annotations

from pathlib import Path
from typing import Dict, Optional, Sequence

from .dumpio import iter_text_frames
from .errors import DrumpostError
from .particles import (
    GEOMETRY_COLUMNS,
    ParticleFrame,
    iter_particle_frames,
    particle_frame_from_text,
    read_vtu_particles,
    step_from_filename,
)

__all__ = ["first_frame", "load_particle_frames", "pick_frame"]


def load_particle_frames(paths: Sequence[Path], steps: Sequence[int]) -> Dict[int, ParticleFrame]:
    """Particle frames at the given steps (files re-read, only the wanted bodies parsed)."""
    want = {int(s) for s in steps}
    out: Dict[int, ParticleFrame] = {}
    for p in paths:
        if str(p).lower().endswith(".vtu"):
            if step_from_filename(p) in want:
                fr = read_vtu_particles(p)
                out[fr.step] = fr
            continue
        fs = step_from_filename(p)
        if fs is not None and fs not in want and len(paths) > 1 and fs > 0:
            # one frame per file named by its step: skip files that cannot hold a wanted step
            continue
        for tf in iter_text_frames(p, want=lambda s: s in want):
            out[tf.step] = particle_frame_from_text(tf)
    return out


def pick_frame(paths: Sequence[Path], step: Optional[int]) -> ParticleFrame:
    """The frame with ``step``, or the last frame when ``step`` is None (read from the last file
    that holds a complete frame: the files are in step order)."""
    if step is not None:
        for fr in iter_particle_frames(paths):
            if fr.step == step:
                return fr
        raise DrumpostError(f"no frame with step {step} in the given dumps")
    for p in reversed(list(paths)):
        last = None
        for fr in iter_particle_frames([p]):
            last = fr
        if last is not None:
            return last
    raise DrumpostError("the given dumps hold no frame")


def first_frame(paths: Sequence[Path]) -> Optional[ParticleFrame]:
    """The first frame of the first file (geometry columns only), or None."""
    return next(iter(iter_particle_frames(list(paths)[:1], columns=GEOMETRY_COLUMNS)), None)
