"""What a running member leaves in its results folder for a long run that spans several stops:
status.json (how far it got, at every progress tick) and, for a study with `keep_frames`, the
particle frames at those revolutions as gzip dumps in frames/ (anyone can recompute S from
them; drumpost reads .dump.gz)."""

from __future__ import annotations

import gzip
import json
import re
import shutil
from datetime import datetime, timezone
from pathlib import Path

from drumpost.atomic import write_text_atomic

from .config import Member, Study

_DUMP_STEP = re.compile(r"particles_(\d+)\.dump(\.gz)?$")


def write_status(resdir: Path, m: Member, study: Study, state: str, **fields: float | str) -> None:
    """status.json: state (filling, rotating, complete), the revolutions reached of the study's,
    wall and CPU time of the attempts so far, ETA, the time of writing (UTC)."""
    resdir.mkdir(parents=True, exist_ok=True)
    now = datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    status = {"member": m.name, "state": state, "revolutions_of": study.revolutions}
    status |= fields | {"updated_utc": now}
    write_text_atomic(resdir / "status.json", json.dumps(status, indent=1) + "\n")


def particle_dumps(rundir: Path) -> dict[int, Path]:
    """The run folder's particle dumps by step."""
    out = {}
    for p in rundir.glob("particles_*.dump*"):
        m = _DUMP_STEP.search(p.name)
        if m:
            out[int(m.group(1))] = p
    return out


def keep_frames(
    rundir: Path, frames: Path, revolutions: tuple[float, ...], steps_per_rev: float
) -> list[Path]:
    """Copy (gzip) the dump nearest to each of `revolutions` into `frames`, once the run has a
    dump at or past it (so the nearest one is final); returns the frames kept so far."""
    dumps = particle_dumps(rundir)
    kept = []
    for rev in revolutions:
        target = rev * steps_per_rev
        if not dumps or max(dumps) < target:
            continue
        step = min(dumps, key=lambda s: (abs(s - target), s))
        dst = frames / f"particles_{step}.dump.gz"
        if not dst.exists():
            frames.mkdir(parents=True, exist_ok=True)
            tmp = dst.with_suffix(".tmp")
            src = dumps[step]
            if src.suffix == ".gz":
                shutil.copyfile(src, tmp)
            else:
                with open(src, "rb") as fin, gzip.open(tmp, "wb") as fout:
                    shutil.copyfileobj(fin, fout)
            tmp.replace(dst)
        kept.append(dst)
    return kept
