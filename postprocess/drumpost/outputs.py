"""Writing outputs without clobbering: existing files are kept unless ``force`` is set."""

from __future__ import annotations

import csv
import math
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Dict, Iterable, Iterator, List, Optional, Sequence

import numpy as np

from .errors import DrumpostError, OutputExistsError, PathLike

__all__ = ["check_all_writable", "check_writable", "fmt", "staged_folder", "write_csv"]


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


@contextmanager
def staged_folder(out: PathLike, force: bool, marker: str) -> Iterator[Path]:
    """A new folder to write ``out``'s content into, moved into place when the block ends
    without error (removed otherwise), so a failed run leaves nothing behind and ``force``
    replaces the whole previous folder. Only a folder holding ``marker`` (a previous output of
    the same kind) is replaced; any other non-empty folder is refused."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise OutputExistsError(f"{out} exists and is not a folder")
    if out.is_dir() and any(out.iterdir()):
        if not force:
            raise OutputExistsError(
                f"folder {out} exists and is not empty; not overwriting (use --force)"
            )
        if not (out / marker).is_file():
            raise OutputExistsError(
                f"folder {out} is not empty and holds no {marker}: --force replaces only a "
                "folder this command wrote; choose another output folder"
            )
    parent = out.absolute().parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.partial-", dir=parent))
    except OSError as exc:
        raise DrumpostError(f"cannot write {out}: {exc.strerror} ({exc.filename})") from None
    try:
        yield tmp
        old = None
        if out.exists():
            old = parent / f".{out.name}.old-{tmp.name.rsplit('-', 1)[-1]}"
            out.rename(old)
        tmp.rename(out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def check_all_writable(paths: Iterable[Optional[PathLike]], force: bool) -> None:
    """Check every output before any work is done, so a run does not fail at the end."""
    for p in paths:
        if p is not None and Path(p).exists() and not force:
            raise OutputExistsError(f"{p} exists; not overwriting it (use --force to overwrite)")
