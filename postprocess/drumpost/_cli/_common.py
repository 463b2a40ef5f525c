"""What several commands share: option groups, option parsing, run discovery."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import List, Optional, Sequence, Tuple

from ..errors import DrumpostError, OptionError
from ..geometry import DrumGeometry
from ..pairs import PairLayout
from ..runfolder import discover_run, natural_sorted
from ..runinfo import TimeAxis, parse_log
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


def cell_arg(text: str) -> Optional[float]:
    if text == "auto":
        return None
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a length in m or 'auto', got {text!r}"
        ) from None
    if not v > 0:
        raise argparse.ArgumentTypeError(f"cell size must be > 0 m, got {text!r}")
    return v


def cell(a, geo: DrumGeometry, paths: Sequence[Path]) -> float:
    """--cell value; 'auto' resolved with the drum diameter and the first frame's particles."""
    if a.cell is not None:
        return a.cell
    from ..frames import first_frame
    from ..segregation import auto_cell

    return auto_cell(geo, first_frame(paths))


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
        "line, else 0.25 = the paper's 500 mm drum)",
    )
    g.add_argument(
        "--cell",
        type=cell_arg,
        default=0.02,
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


def geometry(a, log_path: Optional[Path] = None) -> DrumGeometry:
    radius = a.radius
    if radius is None:
        info = parse_log(getattr(a, "log", None) or log_path)
        radius = info.drum_diameter / 2 if info.drum_diameter else 0.25
    return DrumGeometry(axis=a.axis, centre=tuple(floats(a.centre, 2, "--centre")), radius=radius)


def origin(a) -> Tuple[float, float]:
    return tuple(floats(a.cell_origin, 2, "--cell-origin"))


def layout(a) -> Optional[PairLayout]:
    if a.pair_layout is None and a.history_names is None:
        return None
    return PairLayout.parse(a.pair_layout, a.history_names)


def time_axis(a, log_path: Optional[Path]) -> TimeAxis:
    return TimeAxis.build(a.dt, a.rpm, a.start_step, parse_log(a.log or log_path))


def labels(a, n: int, what: str = "runs") -> Optional[List[str]]:
    """--labels split by commas, checked against the number of runs."""
    if not a.labels:
        return None
    out = a.labels.split(",")
    if len(out) != n:
        raise OptionError(f"--labels gives {len(out)} labels for {n} {what}")
    return out


def expand(inputs: Sequence[str]):
    """Runs as (label, particle files, log): each directory argument is a run folder, all file
    arguments together are one run labelled 'run'."""
    files = [Path(i) for i in inputs if not Path(i).is_dir()]
    missing = [f for f in files if not f.exists()]
    if missing:
        raise DrumpostError(f"no such file: {missing[0]}")
    runs = []
    if files:
        files = natural_sorted(files)
        runs.append(("run", files, log_near(files)))
    for i in inputs:
        if Path(i).is_dir():
            r = discover_run(i)
            runs.append((r.label, r.particles, r.log))
    return runs


def log_near(paths: Sequence[Path]) -> Optional[Path]:
    """log.liggghts next to the first file or one folder up."""
    for base in (paths[0].parent, paths[0].parent.parent):
        cand = base / "log.liggghts"
        if cand.is_file():
            return cand
    return None
