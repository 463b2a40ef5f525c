"""What several commands share: option groups, option parsing, run discovery."""

from __future__ import annotations

import argparse
from dataclasses import dataclass, replace
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

from ..errors import DrumpostError, OptionError, PathLike
from ..geometry import DrumGeometry
from ..pairs import PairLayout
from ..runfolder import RunFolder, discover_run, natural_sorted
from ..runinfo import LogInfo, TimeAxis
from ..runmeta import OutputSchedule, output_schedule, read_params, resolve_radius, run_log
from ..species import SpeciesSpec, parse_type_radius


def floats(text: str, n: int, what: str) -> List[float]:
    """``"a,b"`` -> [a, b]; an OptionError naming ``what`` otherwise."""
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        raise OptionError(f"{what} expects {n} comma-separated numbers, got {text!r}") from None
    if len(vals) != n:
        raise OptionError(f"{what} expects {n} comma-separated numbers, got {text!r}")
    return vals


AUTO = "auto"


def cell_arg(text: str):
    """--cell: AUTO or a positive length in m."""
    if text == AUTO:
        return AUTO
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a length in m or 'auto', got {text!r}"
        ) from None
    if not v > 0:
        raise argparse.ArgumentTypeError(f"cell size must be > 0 m, got {text!r}")
    return v


def cell_option(a) -> Tuple[Optional[float], bool]:
    """(cell in m or None for auto, True when --cell was not given and the default is used)."""
    from ..segregation import PAPER_CELL

    if a.cell is None:
        return PAPER_CELL, True
    return (None if a.cell == AUTO else a.cell), False


def cell(a, geo: DrumGeometry, paths: Sequence[Path]) -> float:
    """--cell value ('auto' resolved with the drum diameter and the first frame's particles),
    checked against the drum radius and the small particles (segregation.resolve_cell)."""
    from ..frames import first_frame
    from ..segregation import resolve_cell

    value, default = cell_option(a)
    frame = first_frame(paths) if paths else None
    return resolve_cell(value, geo, frame, species(a), default=default)


def add_species_geometry(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("species and geometry")
    g.add_argument(
        "--species-by",
        choices=("radius", "type"),
        default="radius",
        help="identify the species by particle radius (default) or by type",
    )
    g.add_argument(
        "--tracked",
        choices=("large", "small"),
        default="large",
        help="with --species-by radius: the species whose fraction a_i is used "
        "(S does not depend on it for two species; default large)",
    )
    g.add_argument(
        "--species-types",
        default="1",
        help="with --species-by type: comma-separated type numbers of the tracked "
        "species (default 1)",
    )
    g.add_argument(
        "--split-radius",
        type=float,
        default=None,
        metavar="M",
        help="radius (m) separating small from large (default: geometric mean of "
        "the smallest and largest radius)",
    )
    g.add_argument(
        "--d-small",
        type=float,
        default=None,
        metavar="M",
        help="unit diameter (m) of the equivalent-particle counts (default: smallest "
        "diameter in the frame)",
    )
    g.add_argument(
        "--type-radius",
        default=None,
        metavar="T=R,...",
        help="radius (m) per type, when the dump has no radius column",
    )
    g.add_argument(
        "--axis",
        choices=("x", "y", "z"),
        default="y",
        help="drum axis direction (default y: cross-section is x-z)",
    )
    g.add_argument(
        "--centre",
        default="0,0",
        metavar="A,B",
        help="drum centre in the cross-section, m (default 0,0)",
    )
    g.add_argument(
        "--radius",
        type=float,
        default=None,
        metavar="M",
        help="inner drum radius, m (default: from the cases' 'drum: D = ...' log "
        "line or run.params' D, else inferred from the particles, with a warning)",
    )
    g.add_argument(
        "--cell",
        type=cell_arg,
        default=None,
        metavar="M|auto",
        help="segregation cell side, m (default 0.02, the paper's Eq. 5-7); 'auto' = drum "
        "diameter / 25 (the paper's ratio) but at least 2 large-particle "
        "diameters, for smaller drums",
    )
    g.add_argument(
        "--cell-origin",
        default="0,0",
        metavar="A,B",
        help="a cell corner, relative to the drum centre, m (default 0,0)",
    )


def add_time(p: argparse.ArgumentParser) -> None:
    t = p.add_argument_group("time")
    t.add_argument(
        "--dt", type=float, default=None, metavar="S", help="time step, s (default: from the log)"
    )
    t.add_argument(
        "--rpm",
        type=float,
        default=None,
        help="drum rotation rate, rev/min (default: from the log's move/mesh period)",
    )
    t.add_argument(
        "--start-step",
        type=int,
        default=0,
        help="step at which the rotation starts (revolutions count from it)",
    )
    t.add_argument(
        "--log",
        default=None,
        metavar="FILE",
        help="LIGGGHTS log to read dt, rotation period, thermo and computes from",
    )


def add_common(p: argparse.ArgumentParser) -> None:
    """Species, geometry, time, --force, --no-progress."""
    add_species_geometry(p)
    add_time(p)
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")


def add_pairs(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("pair dumps")
    g.add_argument(
        "--pair-layout",
        default=None,
        metavar="KEYWORDS",
        help="keywords of the compute pair/gran/local, e.g. 'pos id force "
        "force_normal force_tangential delta' (default: from the log, else "
        "that list, the cases' choice)",
    )
    g.add_argument(
        "--history-names",
        default=None,
        metavar="A,B,...",
        help="names for the history values of the pair dump",
    )
    g.add_argument(
        "--bridge-column",
        default=None,
        metavar="NAME",
        help="pair value holding the liquid-bridge force (N, attractive positive), "
        "e.g. a history name; without it only non-touching pairs count as "
        "bridges",
    )


def species(a) -> SpeciesSpec:
    try:
        types = frozenset(int(t) for t in a.species_types.split(","))
    except ValueError:
        raise OptionError(f"--species-types expects integers, got {a.species_types!r}") from None
    return SpeciesSpec(
        by=a.species_by,
        tracked=a.tracked,
        types=types,
        split_radius=a.split_radius,
        d_small=a.d_small,
        type_radius=parse_type_radius(a.type_radius),
    )


@dataclass
class Context:
    """A run as a command sees it: files, log (completed from run.params), geometry with the
    resolved drum radius, time axis and output schedule."""

    run: RunFolder
    log: LogInfo
    geometry: DrumGeometry
    time_axis: TimeAxis
    schedule: Optional[OutputSchedule]


def context(a, run: RunFolder) -> Context:
    log, params = run_log(getattr(a, "log", None) or run.log, run.root)
    geo = DrumGeometry(axis=a.axis, centre=tuple(floats(a.centre, 2, "--centre")))
    radius, _ = resolve_radius(a.radius, log, params, run.particles, geo)
    return Context(
        run=run,
        log=log,
        geometry=replace(geo, radius=radius),
        time_axis=TimeAxis.build(a.dt, a.rpm, a.start_step, log),
        schedule=output_schedule(log, params, run.particles, run.root),
    )


def files_run(paths: Sequence[PathLike], label: str = "run") -> RunFolder:
    """Dump files given as arguments, as one run: its log is log.liggghts next to them (or one
    folder up), its run.params the one beside that log."""
    files = natural_sorted(paths)
    missing = [f for f in files if not f.exists()]
    if missing:
        raise DrumpostError(f"no such file: {missing[0]}")
    log = log_near(files)
    root = log.parent if log is not None else files[0].parent
    return RunFolder(root=root, label=label, particles=files, log=log, params=read_params(root))


def origin(a) -> Tuple[float, float]:
    return tuple(floats(a.cell_origin, 2, "--cell-origin"))


def layout(a) -> Optional[PairLayout]:
    if a.pair_layout is None and a.history_names is None:
        return None
    return PairLayout.parse(a.pair_layout, a.history_names)


def labels(a, n: int, what: str = "runs") -> Optional[List[str]]:
    """--labels split by commas, checked against the number of runs."""
    if not a.labels:
        return None
    out = a.labels.split(",")
    if len(out) != n:
        raise OptionError(f"--labels gives {len(out)} labels for {n} {what}")
    return out


def expand(inputs: Sequence[str], hint: str) -> List[RunFolder]:
    """Runs of the DUMP arguments: each directory is a run folder, all file arguments together
    are one run labelled 'run'. ``hint``: what to do when a folder holds no particle dumps."""
    files = [Path(i) for i in inputs if not Path(i).is_dir()]
    runs = [files_run(files)] if files else []
    runs += [discover_run(i, particles_hint=hint) for i in inputs if Path(i).is_dir()]
    return runs


def log_near(paths: Sequence[Path]) -> Optional[Path]:
    """log.liggghts next to the first file or one folder up."""
    for base in (paths[0].parent, paths[0].parent.parent):
        cand = base / "log.liggghts"
        if cand.is_file():
            return cand
    return None


GROUP_HELP = (
    "an ensemble: its label, then its runs (the same case and setting with other insertion "
    "seeds), e.g. --group dry runs/dry_s1 runs/dry_s2; repeatable; members are labelled by "
    "their folder or file names and must share one output schedule; plateaus and the paper's "
    "checks are then those of the ensemble (mean over members, SE from their spread)"
)


def add_groups(p: argparse.ArgumentParser) -> None:
    p.add_argument("--group", action="append", nargs="+", metavar=("LABEL", "RUN"), help=GROUP_HELP)


def groups(a) -> List[Tuple[str, List[str]]]:
    """--group LABEL RUN [RUN ...] options as (label, runs); OptionError for a group without
    runs or a label that is a path."""
    out: List[Tuple[str, List[str]]] = []
    for item in a.group or []:
        label, runs = item[0], item[1:]
        if "/" in label or "\\" in label:
            raise OptionError(
                f"--group {label}: the first value is the group's label (a word such as dry), "
                "then its runs: --group LABEL RUN [RUN ...]"
            )
        if not runs:
            raise OptionError(f"--group {label}: no runs; use --group LABEL RUN [RUN ...]")
        out.append((label, list(runs)))
    labels = [g for g, _ in out]
    if len(set(labels)) != len(labels):
        raise OptionError(f"--group labels must differ, got {labels}")
    return out
