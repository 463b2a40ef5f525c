"""Writing outputs without clobbering: existing files are kept unless ``force`` is set."""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Sequence

import numpy as np

from .errors import OutputExistsError, PathLike

__all__ = ["check_writable", "write_csv", "fmt"]


def check_writable(path: PathLike, force: bool) -> Path:
    """Raise OutputExistsError if ``path`` exists and not ``force``; create parent folders."""
    p = Path(path)
    if p.exists() and not force:
        raise OutputExistsError(f"{p} exists; not overwriting it (use --force to overwrite)")
    p.parent.mkdir(parents=True, exist_ok=True)
    return p


def fmt(value: object) -> str:
    """CSV cell: '' for None/NaN, repr-precise floats, str otherwise."""
    if value is None:
        return ""
    if isinstance(value, (float, np.floating)):
        if math.isnan(value):
            return ""
        return repr(float(value))
    if isinstance(value, np.integer):
        return str(int(value))
    return str(value)


def write_csv(
    path: PathLike, rows: Sequence[Dict[str, object]], columns: Sequence[str], force: bool = False
) -> Path:
    p = check_writable(path, force)
    with open(p, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for r in rows:
            w.writerow([fmt(r.get(c)) for c in columns])
    return p


def read_csv(path: PathLike) -> List[Dict[str, str]]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def check_all_writable(paths: Iterable[Optional[PathLike]], force: bool) -> None:
    """Check every output before any work is done, so a run does not fail at the end."""
    for p in paths:
        if p is not None and Path(p).exists() and not force:
            raise OutputExistsError(f"{p} exists; not overwriting it (use --force to overwrite)")
