"""Write LIGGGHTS-format text dumps (for exporting data and for making test inputs)."""

from __future__ import annotations

import gzip
from pathlib import Path
from typing import Dict, Optional, Sequence

import numpy as np

from .errors import PathLike

__all__ = ["write_text_dump"]


def write_text_dump(
    path: PathLike,
    frames: Sequence[Dict[str, object]],
    label: str = "ATOMS",
    box: Optional[np.ndarray] = None,
    mode: str = "w",
    float_format: str = "%.9g",
) -> Path:
    """Write frames ``{"step": int, "columns": [names], "data": (n, ncol) array}``.

    ``label`` is ATOMS (dump custom) or ENTRIES (dump local). A ``.gz`` suffix compresses.
    Integer-valued columns named id/type/id1/id2 are written as integers, the others with
    ``float_format`` (LIGGGHTS itself writes ``%g``, 6 significant digits).
    """
    p = Path(path)
    box = np.array([[-0.3, 0.3], [-0.01, 0.01], [-0.3, 0.3]]) if box is None else box
    opener = gzip.open if p.suffix == ".gz" else open
    with opener(p, mode + "t") as fh:  # type: ignore[operator]
        for fr in frames:
            cols = list(fr["columns"])  # type: ignore[arg-type]
            data = np.asarray(fr["data"], dtype=float)
            fh.write(f"ITEM: TIMESTEP\n{int(fr['step'])}\n")  # type: ignore[arg-type]
            fh.write(f"ITEM: NUMBER OF {label}\n{data.shape[0]}\n")
            fh.write("ITEM: BOX BOUNDS ff ff ff\n")
            for lo, hi in box:
                fh.write(f"{lo:g} {hi:g}\n")
            fh.write(f"ITEM: {label} {' '.join(cols)}\n")
            fmts = [
                "%d" if c in ("id", "type", "id1", "id2", "periodic") else float_format
                for c in cols
            ]
            if data.shape[0]:
                np.savetxt(fh, data, fmt=fmts, delimiter=" ")
    return p
