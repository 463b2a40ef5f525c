"""Run-folder convention (see docs/postprocessing.md) and file discovery.

A run folder holds particle dumps, pair dumps and the log::

    RUN/log.liggghts
    RUN/dump/particles_<step>.txt[.gz]   (or one multi-frame file, or .vtu)
    RUN/dump/pairs_<step>.txt[.gz]       dump local of compute pair/gran/local
    RUN/dump/bridges_<step>.txt[.gz]     optional separate bridge-force pair dump

``dump/`` may also be ``post/`` (the LIGGGHTS examples' habit) or the run folder itself. Every
pattern is an option. Files are ordered by the step number in their names (natural order), so
``particles_1000`` comes before ``particles_20000``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence

from .errors import DrumpostError, PathLike

__all__ = ["RunFolder", "discover_run", "natural_sorted"]

_SUBDIRS = ("dump", "post", ".")
_TEXT_EXT = re.compile(r"\.(txt|dump|liggghts|lammpstrj|atom|local)(\.gz)?$|\.gz$|_\d+$")


def _natural_key(p: Path):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", p.name)]


def natural_sorted(paths: Sequence[PathLike]) -> List[Path]:
    return sorted((Path(p) for p in paths), key=_natural_key)


def _one_kind(files: List[Path], where: Path, what: str) -> List[Path]:
    """Refuse a mix of gzip and plain dumps: one run writes one kind, so a mix holds files of
    two runs (or two outputs of one run that would both be read)."""
    gz = [p for p in files if p.name.lower().endswith(".gz")]
    if gz and len(gz) != len(files):
        plain = [p for p in files if not p.name.lower().endswith(".gz")]
        raise DrumpostError(
            f"{where} holds both gzip and plain {what} dumps ({plain[0].name}, {gz[0].name}, "
            f"...: {len(plain)} plain, {len(gz)} gzip); a run writes one kind: move the other "
            "kind out of the folder"
        )
    return natural_sorted(files)


def _find(root: Path, stem: str, pattern: Optional[str]) -> List[Path]:
    if pattern:
        return _one_kind([p for p in root.glob(pattern) if p.is_file()], root, stem)
    for sub in _SUBDIRS:
        d = root / sub
        if not d.is_dir():
            continue
        cands = [p for p in d.glob(stem + "*") if p.is_file()]
        text = [p for p in cands if _TEXT_EXT.search(p.name)]
        if text:
            return _one_kind(text, d, stem)
        vtu = [p for p in cands if p.name.lower().endswith(".vtu")]
        if vtu:
            return natural_sorted(vtu)
    return []


@dataclass
class RunFolder:
    root: Path
    label: str
    particles: List[Path] = field(default_factory=list)
    pairs: List[Path] = field(default_factory=list)
    bridges: List[Path] = field(default_factory=list)
    log: Optional[Path] = None
    params: Dict[str, str] = field(default_factory=dict)  # run.params, {} if absent


def discover_run(
    root: PathLike,
    label: Optional[str] = None,
    particles: Optional[str] = None,
    pairs: Optional[str] = None,
    bridges: Optional[str] = None,
    log: Optional[str] = None,
    particles_hint: str = "pass --particles GLOB",
) -> RunFolder:
    """Find the files of a run folder; patterns are globs relative to the folder.
    ``particles_hint``: what the calling command offers when no particle dump is found."""
    root = Path(root)
    if not root.is_dir():
        raise DrumpostError(f"run folder {root} does not exist or is not a directory")
    run = RunFolder(root=root, label=label or root.resolve().name)
    run.particles = _find(root, "particles", particles)
    run.pairs = _find(root, "pairs", pairs)
    run.bridges = _find(root, "bridges", bridges)
    if log:
        p = root / log
        run.log = p if p.is_file() else None
    else:
        for cand in (
            [root / "log.liggghts"] + sorted(root.glob("*.log")) + sorted(root.glob("log*"))
        ):
            if cand.is_file():
                run.log = cand
                break
    if not run.particles:
        where = particles or "dump/particles*, post/particles*, particles*"
        raise DrumpostError(
            f"no particle dumps found in run folder {root} (looked for {where}); " + particles_hint
        )
    from .runmeta import read_params

    run.params = read_params(root)
    return run
