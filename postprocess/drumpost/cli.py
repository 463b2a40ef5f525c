"""Command line: ``drumpost <subcommand> --help``."""
from __future__ import annotations

import argparse
import json
import sys
import warnings
from pathlib import Path
from typing import List, Optional, Sequence

import numpy as np

from . import __version__
from .errors import DrumpostError, OptionError
from .geometry import DrumGeometry
from .outputs import check_all_writable, write_csv
from .pairs import PairLayout
from .runfolder import discover_run, natural_sorted
from .runinfo import TimeAxis, parse_log
from .series import CSV_COLUMNS, Series, segregation_series, series_from_csv
from .species import SpeciesSpec, parse_type_radius
from .stages import detect_stages

DESCRIPTION = """Post-processing of LIGGGHTS rotating-drum runs (Gao et al. 2011 reproduction):
segregation index S(t), mixing stages, petal/moon pattern, force networks, pictures, animation,
validation and reports. Lengths in m on input, mm in figures. See docs/postprocessing.md."""


def _floats(text: str, n: int, what: str) -> List[float]:
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        raise OptionError(f"{what} expects {n} comma-separated numbers, got {text!r}") from None
    if len(vals) != n:
        raise OptionError(f"{what} expects {n} comma-separated numbers, got {text!r}")
    return vals


def _cell_arg(text: str) -> Optional[float]:
    if text == "auto":
        return None
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a length in m or 'auto', got {text!r}")
    if not v > 0:
        raise argparse.ArgumentTypeError(f"cell size must be > 0 m, got {text!r}")
    return v


def _cell(a, geo: DrumGeometry, paths: Sequence[Path]) -> float:
    """--cell value; 'auto' resolved with the drum diameter and the first frame's particles."""
    if a.cell is not None:
        return a.cell
    from .particles import GEOMETRY_COLUMNS, iter_particle_frames
    from .segregation import auto_cell
    first = next(iter(iter_particle_frames(list(paths)[:1], columns=GEOMETRY_COLUMNS)), None)
    return auto_cell(geo, first)


# ----------------------------------------------------------------------------- option groups
def _add_common(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("species and geometry")
    g.add_argument("--species-by", choices=("radius", "type"), default="radius",
                   help="identify the species by particle radius (default) or by type")
    g.add_argument("--tracked", choices=("large", "small"), default="large",
                   help="with --species-by radius: the species whose fraction a_i is used "
                        "(S does not depend on it for two species; default large)")
    g.add_argument("--species-types", default="1",
                   help="with --species-by type: comma-separated type numbers of the tracked "
                        "species (default 1)")
    g.add_argument("--split-radius", type=float, default=None, metavar="M",
                   help="radius (m) separating small from large (default: geometric mean of "
                        "the smallest and largest radius)")
    g.add_argument("--d-small", type=float, default=None, metavar="M",
                   help="unit diameter (m) of the equivalent-particle counts (default: smallest "
                        "diameter in the frame)")
    g.add_argument("--type-radius", default=None, metavar="T=R,...",
                   help="radius (m) per type, when the dump has no radius column")
    g.add_argument("--axis", choices=("x", "y", "z"), default="y",
                   help="drum axis direction (default y: cross-section is x-z)")
    g.add_argument("--centre", default="0,0", metavar="A,B",
                   help="drum centre in the cross-section, m (default 0,0)")
    g.add_argument("--radius", type=float, default=None, metavar="M",
                   help="inner drum radius, m (default: from the cases' 'drum: D = ...' log "
                        "line, else 0.25 = the paper's 500 mm drum)")
    g.add_argument("--cell", type=_cell_arg, default=0.02, metavar="M|auto",
                   help="segregation cell side, m (default 0.02, the paper's Eq. 5-7); 'auto' = drum "
                        "diameter / 25 (the paper's ratio) but at least 2 large-particle "
                        "diameters, for smaller drums")
    g.add_argument("--cell-origin", default="0,0", metavar="A,B",
                   help="a cell corner, relative to the drum centre, m (default 0,0)")
    t = p.add_argument_group("time")
    t.add_argument("--dt", type=float, default=None, metavar="S",
                   help="time step, s (default: from the log)")
    t.add_argument("--rpm", type=float, default=None,
                   help="drum rotation rate, rev/min (default: from the log's move/mesh period)")
    t.add_argument("--start-step", type=int, default=0,
                   help="step at which the rotation starts (revolutions count from it)")
    t.add_argument("--log", default=None, metavar="FILE",
                   help="LIGGGHTS log to read dt, rotation period, thermo and computes from")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")


def _add_pairs(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("pair dumps")
    g.add_argument("--pair-layout", default=None, metavar="KEYWORDS",
                   help="keywords of the compute pair/gran/local, e.g. 'pos id force "
                        "force_normal force_tangential delta' (default: from the log, else "
                        "that list, the cases' choice)")
    g.add_argument("--history-names", default=None, metavar="A,B,...",
                   help="names for the history values of the pair dump")
    g.add_argument("--bridge-column", default=None, metavar="NAME",
                   help="pair value holding the liquid-bridge force (N, attractive positive), "
                        "e.g. a history name; without it only non-touching pairs count as "
                        "bridges")


def _species(a) -> SpeciesSpec:
    try:
        types = frozenset(int(t) for t in a.species_types.split(","))
    except ValueError:
        raise OptionError(f"--species-types expects integers, got {a.species_types!r}") from None
    return SpeciesSpec(by=a.species_by, tracked=a.tracked, types=types,
                       split_radius=a.split_radius, d_small=a.d_small,
                       type_radius=parse_type_radius(a.type_radius))


def _geometry(a, log_path: Optional[Path] = None) -> DrumGeometry:
    radius = a.radius
    if radius is None:
        info = parse_log(getattr(a, "log", None) or log_path)
        radius = info.drum_diameter / 2 if info.drum_diameter else 0.25
    return DrumGeometry(axis=a.axis, centre=tuple(_floats(a.centre, 2, "--centre")),
                        radius=radius)


def _origin(a):
    return tuple(_floats(a.cell_origin, 2, "--cell-origin"))


def _layout(a) -> Optional[PairLayout]:
    if a.pair_layout is None and a.history_names is None:
        return None
    return PairLayout.parse(a.pair_layout, a.history_names)


def _time_axis(a, log_path: Optional[Path]) -> TimeAxis:
    return TimeAxis.build(a.dt, a.rpm, a.start_step, parse_log(a.log or log_path))


def _expand(inputs: Sequence[str]):
    """Runs as (label, particle files, log): each directory argument is a run folder, all file
    arguments together are one run labelled 'run'."""
    files = [Path(i) for i in inputs if not Path(i).is_dir()]
    missing = [f for f in files if not f.exists()]
    if missing:
        raise DrumpostError(f"no such file: {missing[0]}")
    runs = []
    if files:
        files = natural_sorted(files)
        runs.append(("run", files, _log_near(files)))
    for i in inputs:
        if Path(i).is_dir():
            r = discover_run(i)
            runs.append((r.label, r.particles, r.log))
    return runs


def _log_near(paths: Sequence[Path]) -> Optional[Path]:
    for base in (paths[0].parent, paths[0].parent.parent):
        cand = base / "log.liggghts"
        if cand.is_file():
            return cand
    return None


# ----------------------------------------------------------------------------- subcommands
def cmd_segregation(a) -> int:
    runs = _expand(a.dumps)
    labels = a.labels.split(",") if a.labels else None
    if labels and len(labels) != len(runs):
        raise OptionError(f"--labels gives {len(labels)} labels for {len(runs)} runs")
    check_all_writable([a.csv, a.plot], a.force)
    series: List[Series] = []
    for k, (label, paths, log) in enumerate(runs):
        label = labels[k] if labels else label
        ta = _time_axis(a, log)
        geo = _geometry(a, log)
        series.append(segregation_series(paths, label, _species(a), geo, _cell(a, geo, paths),
                                         _origin(a), ta, progress=not a.no_progress))
    for spec in a.overlay or []:
        lab, _, path = spec.rpartition("=")
        series.append(series_from_csv(path, lab or None))
    if a.csv:
        if len(runs) == 1:
            write_csv(a.csv, series[0].rows, CSV_COLUMNS, a.force)
        else:
            rows = [{"run": s.label, **r} for s in series[:len(runs)] for r in s.rows]
            write_csv(a.csv, rows, ("run",) + CSV_COLUMNS, a.force)
    stages = []
    for s in series:
        x, xl = s.x()
        st = detect_stages(x, s.array("S"))
        stages.append(st)
        if not a.quiet:
            print(f"# {s.label}: {len(s.rows)} frames, S first {s.array('S')[0]:.4f}, "
                  f"last {s.array('S')[-1]:.4f}")
            if st:
                print(f"#   stages ({xl}): fast mixing ends {st.x_fast_end:.4g}, steady from "
                      f"{st.x_steady_start:.4g} at S_ss = {st.S_steady:.4f} "
                      f"(reached: {'yes' if st.steady_reached else 'no'})")
    if not a.csv and not a.quiet:
        w = "run," if len(series) > 1 else ""
        print(w + ",".join(CSV_COLUMNS))
        for s in series:
            for r in s.rows:
                vals = [("" if r.get(c) in (None, "") else str(r.get(c))) for c in CSV_COLUMNS]
                print((s.label + "," if len(series) > 1 else "") + ",".join(vals))
    if a.plot:
        from .plots import segregation_figure
        curves = []
        for s in series:
            x, xl = s.x()
            curves.append({"label": s.label, "x": x, "S": s.array("S")})
        segregation_figure(curves, Path(a.plot), xlabel=xl,
                           stages=stages if a.show_stages else None)
    return 0


def cmd_stages(a) -> int:
    out = []
    for path in a.csv:
        s = series_from_csv(path)
        x, xl = s.x()
        st = detect_stages(x, s.array("S"), window=a.window, tail=a.tail, band_min=a.band_min,
                           slope_fraction=a.slope_fraction)
        row = {"file": str(path), "x": xl}
        row.update(st.as_dict() if st else {"error": "fewer than 5 frames"})
        out.append(row)
    print(json.dumps(out if len(out) > 1 else out[0], indent=2))
    return 0


def _pick_frame(paths: Sequence[Path], step: Optional[int]):
    from .particles import iter_particle_frames
    last = None
    for fr in iter_particle_frames(paths):
        if step is not None and fr.step == step:
            return fr
        last = fr
    if step is not None:
        raise DrumpostError(f"no frame with step {step} in the given dumps")
    if last is None:
        raise DrumpostError("the given dumps hold no frame")
    return last


def cmd_snapshot(a) -> int:
    from .plots import composition_figure, particle_figure
    from .report import load_particle_frames
    from .segregation import segregation_of_frame
    paths = natural_sorted(a.dumps)
    ta = _time_axis(a, _log_near(paths))
    sp, geo = _species(a), _geometry(a, _log_near(paths))
    if a.step:
        steps = [int(s) for s in a.step.split(",")]
    else:
        s = segregation_series(paths, "run", sp, geo, _cell(a, geo, paths), _origin(a), ta,
                               progress=not a.no_progress)
        if a.time:
            t = s.array("time")
            if not np.all(np.isfinite(t)):
                raise OptionError("--time needs frame times: give --dt or a log")
            st = [int(r["step"]) for r in s.rows]
            steps = sorted({st[int(np.argmin(np.abs(t - float(x))))]
                            for x in a.time.split(",")})
        else:
            steps = [int(s.rows[-1]["step"])]
    out = Path(a.output)
    frames = load_particle_frames(paths, steps)
    planned = []
    for st in steps:
        if st not in frames:
            raise DrumpostError(f"no frame with step {st} in the given dumps")
        planned.append((st, out / f"snapshot_{st}.png"))
        if a.composition:
            planned.append((st, out / f"composition_{st}.png"))
    check_all_writable([p for _, p in planned], a.force)
    out.mkdir(parents=True, exist_ok=True)
    for st, p in planned:
        fr = frames[st]
        t = ta.time(st, fr.time)
        rev = ta.revolutions(st, t)
        cs = segregation_of_frame(fr, sp, geo, _cell(a, geo, paths), _origin(a))
        when = f"t = {t:.1f} s" if t is not None else f"step {st}"
        if rev is not None:
            when += f" ({rev:.2f} rev)"
        if p.name.startswith("snapshot"):
            particle_figure(fr, sp, geo, f"{a.title} {when}, S = {cs.index():.3f}".strip(), p)
        else:
            composition_figure(cs, geo, f"{a.title} {when}, S = {cs.index():.3f}".strip(), p)
        print(p)
    return 0


def cmd_animate(a) -> int:
    from .animate import make_animation
    paths = natural_sorted(a.dumps)
    check_all_writable([a.output], a.force)
    geo = _geometry(a, _log_near(paths))
    n = make_animation(paths, a.output, _species(a), geo, _time_axis(a, _log_near(paths)),
                       fps=a.fps, every=a.every, dpi=a.dpi, title=a.title,
                       cell=_cell(a, geo, paths), progress=not a.no_progress)
    print(f"{a.output}: {n} frames")
    return 0


def cmd_forces(a) -> int:
    from .forces import bridge_chains, build_networks, network_stats
    from .pairs import history_names_for, iter_pair_frames
    from .plots import force_distribution_figure, force_network_figure
    from .report import load_particle_frames
    paths = natural_sorted(a.pairs)
    check_all_writable([a.contacts_plot, a.bridges_plot, a.stats, a.histogram], a.force)
    log = parse_log(a.log or _log_near(paths))
    lay = _layout(a)
    frame = None
    hist = history_names_for(log.pair_models)
    for fr in iter_pair_frames(paths, lay, log.pair_computes, hist):
        if a.step is None or fr.step == a.step:
            frame = fr
            if a.step is not None:
                break
    if frame is None:
        raise DrumpostError("no pair frame" + (f" with step {a.step}" if a.step else ""))
    particles = None
    if a.particles:
        pp = natural_sorted(a.particles)
        got = load_particle_frames(pp, [frame.step])
        particles = got.get(frame.step) or _pick_frame(pp, None)
    geo, sp = _geometry(a, _log_near(paths)), _species(a)
    net = build_networks(frame, particles, geo, a.bridge_column, a.measure)
    if a.bridges:
        bl = list(iter_pair_frames(natural_sorted(a.bridges), lay, log.pair_computes, hist))
        match = [b for b in bl if b.step == frame.step] or bl[-1:]
        if match:
            net.bridges = bridge_chains(match[0], particles, geo, a.bridge_column)
            net.bridges_complete = True
    stats = network_stats(net, particles, sp)
    for k, v in stats.items():
        print(f"{k}: {v}")
    if a.stats:
        write_csv(a.stats, [stats], list(stats), a.force)
    if a.histogram:
        force_distribution_figure([{"label": "contacts", "force": net.contacts.force},
                                   {"label": "bridges", "force": net.bridges.force, "ls": "--"}],
                                  Path(a.histogram))
    if a.contacts_plot:
        force_network_figure(net.contacts, geo, f"contact force chains, step {frame.step}",
                             Path(a.contacts_plot))
    if a.bridges_plot:
        force_network_figure(net.bridges, geo, f"liquid-bridge force chains, step {frame.step}",
                             Path(a.bridges_plot), cmap="viridis_r")
    return 0


def cmd_pattern(a) -> int:
    from .pattern import classify_pattern
    paths = natural_sorted(a.dumps)
    fr = _pick_frame(paths, a.step)
    res = classify_pattern(fr, _species(a), _geometry(a, _log_near(paths)), n_theta=a.n_theta,
                           m_max=a.m_max,
                           min_amplitude=a.min_amplitude, min_core_contrast=a.min_core_contrast)
    d = {"step": fr.step, **res.as_dict(), "spectrum": res.spectrum}
    print(json.dumps(d, indent=2))
    if a.plot:
        from .plots import pattern_spectrum_figure
        check_all_writable([a.plot], a.force)
        pattern_spectrum_figure([{"label": f"step {fr.step}", **d}], Path(a.plot))
    return 0


def cmd_validate(a) -> int:
    from .validate import compare_to_reference, qualitative_checks, read_reference
    labels = a.labels.split(",") if a.labels else None
    runs: List[Series] = []
    for k, item in enumerate(a.runs):
        lab = labels[k] if labels and k < len(labels) else None
        if Path(item).is_dir():
            run = discover_run(item, label=lab)
            ta = _time_axis(a, run.log)
            geo = _geometry(a, run.log)
            runs.append(segregation_series(run.particles, run.label, _species(a), geo,
                                           _cell(a, geo, run.particles), _origin(a), ta,
                                           progress=not a.no_progress))
        else:
            runs.append(series_from_csv(item, lab))
    check_all_writable([a.json, a.plot], a.force)
    checks = qualitative_checks(runs, tol_s0=a.tol_s0)
    result = {"checks": [c.as_dict() for c in checks], "references": []}
    refs = {}
    for spec in a.reference or []:
        lab, sep, path = spec.partition("=")
        if not sep:
            lab, path = runs[0].label, spec
        match = [r for r in runs if r.label == lab]
        if not match:
            raise OptionError(f"--reference {spec}: no run labelled {lab!r} "
                              f"(runs: {[r.label for r in runs]})")
        ref = read_reference(path)
        refs[lab] = ref
        result["references"].append({"run": lab, "reference": path,
                                     **compare_to_reference(match[0], ref)})
    for c in checks:
        d = c.as_dict()
        print(f"{d['result']:5s} {d['check']:18s} {d['run']:10s} {d['value']}  [{d['criterion']}]")
    for r in result["references"]:
        print(f"ref   {r['run']}: RMS {r['rms_difference']:.4f} over {r['n_compared']} points, "
              f"plateau diff {r['plateau_difference']:.4f}, steady from {r['steady_start_run']:.3g}"
              f" (reference {r['steady_start_reference']:.3g})")
    if a.json:
        Path(a.json).write_text(json.dumps(result, indent=2, default=float))
    if a.plot:
        from .plots import segregation_figure
        curves = [{"label": r.label, "x": r.x()[0], "S": r.array("S")} for r in runs]
        ref = None
        if refs:
            lab, rr = next(iter(refs.items()))
            ref = {"x": rr["revolutions"], "S": rr["S"], "label": f"reference ({lab})"}
        segregation_figure(curves, Path(a.plot), xlabel=runs[0].x()[1], reference=ref)
    failed = any(c.passed is False for c in checks)
    return 1 if failed and not a.no_fail else 0


def cmd_report(a) -> int:
    from .report import ReportOptions, make_report
    labels = a.labels.split(",") if a.labels else [None] * len(a.runs)
    if len(labels) != len(a.runs):
        raise OptionError(f"--labels gives {len(labels)} labels for {len(a.runs)} runs")
    runs = [discover_run(r, label=lab, particles=a.particles, pairs=a.pairs, bridges=a.bridges,
                         log=a.log) for r, lab in zip(a.runs, labels)]
    times = [float(t) for t in a.times.split(",")] if a.times else None
    opts = ReportOptions(species=_species(a), geometry=_geometry(a), cell=a.cell,
                         radius_from_log=a.radius is None,
                         origin=_origin(a), dt=a.dt, rpm=a.rpm, start_step=a.start_step,
                         times=times, layout=_layout(a), bridge_column=a.bridge_column,
                         animation=a.animation, fps=a.fps, progress=not a.no_progress,
                         dpi=a.dpi)
    md = make_report(runs, Path(a.output), opts, force=a.force)
    print(f"report written: {md} (and summary.html, figures, CSVs in {md.parent})")
    return 0


def cmd_info(a) -> int:
    from .dumpio import iter_text_frames
    for p in natural_sorted(a.dumps):
        if str(p).lower().endswith(".vtu"):
            from .particles import read_vtu_particles
            fr = read_vtu_particles(p)
            print(f"{p}: vtu, step {fr.step}, {fr.n} points, columns {' '.join(fr.columns)}")
            continue
        for tf in iter_text_frames(p):
            print(f"{p}: frame {tf.index_in_file}, step {tf.step}, {tf.n} {tf.label.lower()}, "
                  f"columns {' '.join(tf.columns)}")
    return 0


# ----------------------------------------------------------------------------- parser
def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="drumpost", description=DESCRIPTION)
    ap.add_argument("--version", action="version", version=f"drumpost {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    p = sub.add_parser("segregation", help="segregation index S per frame (Gao et al. 2011, Eq. 5-7)",
                       description="Segregation index S of every frame. DUMP arguments that are "
                                   "files form one run; each directory argument is a run folder "
                                   "(its particle dumps), so several runs can be overlaid.")
    p.add_argument("dumps", nargs="+", metavar="DUMP", help="particle dump files or run folders")
    p.add_argument("--csv", help="write step,time,revolutions,S (with a leading 'run' column "
                                 "for several runs)")
    p.add_argument("--plot", help="write the S curve(s) as PNG")
    p.add_argument("--labels", help="comma-separated run labels (e.g. dry,wet)")
    p.add_argument("--overlay", action="append", metavar="LABEL=CSV",
                   help="add a curve from a CSV written earlier (repeatable)")
    p.add_argument("--show-stages", action="store_true", help="mark the mixing stages in --plot")
    p.add_argument("--quiet", action="store_true", help="print nothing")
    _add_common(p)
    p.set_defaults(func=cmd_segregation)

    p = sub.add_parser("stages", help="mixing stages of S curves (fast, competition, steady)",
                       description="Apply the documented stage rule to S CSVs; prints JSON.")
    p.add_argument("csv", nargs="+", help="CSV files written by 'drumpost segregation'")
    p.add_argument("--window", type=int, default=5, help="smoothing window, points")
    p.add_argument("--tail", type=float, default=0.2, help="final fraction used for the plateau")
    p.add_argument("--band-min", type=float, default=0.01, help="minimum plateau half-band in S")
    p.add_argument("--slope-fraction", type=float, default=0.25,
                   help="fast mixing ends when -dS/dx falls below this fraction of its peak")
    p.set_defaults(func=cmd_stages)

    p = sub.add_parser("snapshot", help="species-coloured cross-section pictures",
                       description="Pictures of chosen frames (default: the last).")
    p.add_argument("dumps", nargs="+", metavar="DUMP")
    p.add_argument("-o", "--output", default="snapshots", help="output folder")
    p.add_argument("--time", help="comma-separated times, s (nearest frames)")
    p.add_argument("--step", help="comma-separated steps")
    p.add_argument("--composition", action="store_true",
                   help="also the map of the per-cell volume fraction a_i")
    p.add_argument("--title", default="", help="title prefix")
    _add_common(p)
    p.set_defaults(func=cmd_snapshot)

    p = sub.add_parser("animate", help="animation of a run (GIF via pillow, MP4 with ffmpeg)",
                       description="One picture per frame, written as GIF or MP4.")
    p.add_argument("dumps", nargs="+", metavar="DUMP")
    p.add_argument("-o", "--output", required=True, help="output .gif or .mp4")
    p.add_argument("--fps", type=float, default=5.0, help="frames per second")
    p.add_argument("--every", type=int, default=1, help="use every N-th frame")
    p.add_argument("--dpi", type=int, default=80, help="resolution")
    p.add_argument("--title", default="", help="title prefix")
    _add_common(p)
    p.set_defaults(func=cmd_animate)

    p = sub.add_parser("forces", help="contact and liquid-bridge force chains and statistics",
                       description="Force networks of one pair frame (default: the last): "
                                   "coordination number, f/<f> distribution, LL/SS/LS shares, "
                                   "bridges per particle; pictures of the chains.")
    p.add_argument("pairs", nargs="+", metavar="PAIRDUMP",
                   help="dump local files of compute pair/gran/local (or .vtu)")
    p.add_argument("--particles", nargs="+", metavar="DUMP",
                   help="particle dumps (species, radii, ids; positions if the pairs lack pos)")
    p.add_argument("--bridges", nargs="+", metavar="DUMP",
                   help="separate bridge-force pair dumps, if the run writes them")
    p.add_argument("--step", type=int, help="pair frame to use (default last)")
    p.add_argument("--measure", choices=("normal", "total"), default="normal",
                   help="contact force magnitude: normal part (Gao et al. 2011, Fig. 7) or total")
    p.add_argument("--contacts-plot", help="PNG of the contact-force chains")
    p.add_argument("--bridges-plot", help="PNG of the liquid-bridge-force chains")
    p.add_argument("--histogram", help="PNG of the f/<f> distributions")
    p.add_argument("--stats", help="CSV of the statistics")
    _add_pairs(p)
    _add_common(p)
    p.set_defaults(func=cmd_forces)

    p = sub.add_parser("pattern", help="classify the pattern: petal (with count) / moon / mixed",
                       description="Angular Fourier spectrum of the large-particle fraction on "
                                   "rings about the bed centroid (rule in docs).")
    p.add_argument("dumps", nargs="+", metavar="DUMP")
    p.add_argument("--step", type=int, help="frame (default last)")
    p.add_argument("--n-theta", type=int, default=None,
                   help="angular bins (default 36, fewer for a sparse bed)")
    p.add_argument("--m-max", type=int, default=12, help="largest mode considered")
    p.add_argument("--min-amplitude", type=float, default=0.08,
                   help="smallest petal amplitude of the large fraction")
    p.add_argument("--min-core-contrast", type=float, default=0.15,
                   help="outer minus inner large fraction needed for 'moon'")
    p.add_argument("--plot", help="PNG of the spectrum")
    _add_common(p)
    p.set_defaults(func=cmd_pattern)

    p = sub.add_parser("validate", help="the paper's qualitative findings; compare with references",
                       description="Checks S0 ~ 0.5, fast fall, plateau, S_wet < S_dry (labels "
                                   "containing 'dry'/'wet'); with --reference, RMS and plateau "
                                   "differences against a CSV with columns revolutions,S[,S_err]. "
                                   "Exit status 1 if a check fails.")
    p.add_argument("runs", nargs="+", metavar="RUN", help="S CSVs or run folders")
    p.add_argument("--labels", help="comma-separated labels (e.g. dry,wet)")
    p.add_argument("--reference", action="append", metavar="[LABEL=]CSV",
                   help="reference curve for the run LABEL (repeatable)")
    p.add_argument("--tol-s0", type=float, default=0.05, help="tolerance of S0 about 0.5")
    p.add_argument("--json", help="write the results as JSON")
    p.add_argument("--plot", help="PNG of the runs and the reference")
    p.add_argument("--no-fail", action="store_true", help="exit 0 even if a check fails")
    _add_common(p)
    p.set_defaults(func=cmd_validate)

    p = sub.add_parser("report", help="run folder(s) -> figures, CSVs, summary.md/.html",
                       description="Full report of one run or a dry + wet pair.")
    p.add_argument("runs", nargs="+", metavar="RUN", help="run folders")
    p.add_argument("-o", "--output", required=True, help="report folder (must be new or empty "
                                                         "unless --force)")
    p.add_argument("--labels", help="comma-separated run labels (default: folder names)")
    p.add_argument("--particles", help="glob of particle dumps in a run folder")
    p.add_argument("--pairs", help="glob of pair dumps in a run folder")
    p.add_argument("--bridges", help="glob of separate bridge dumps in a run folder")
    p.add_argument("--times", help="snapshot times, s (default: the paper's 120,260,340,360 "
                                   "within the run, else 4 evenly spaced frames)")
    p.add_argument("--animation", action="store_true", help="also write an animation per run")
    p.add_argument("--dpi", type=int, default=150,
                   help="resolution of the figures (default 150; 200-300 for paper-scale beds)")
    p.add_argument("--fps", type=float, default=5.0, help="animation frames per second")
    _add_pairs(p)
    _add_common(p)
    p.set_defaults(func=cmd_report)

    p = sub.add_parser("info", help="list the frames and columns of dump files",
                       description="Frames, steps, counts and column names of dumps.")
    p.add_argument("dumps", nargs="+", metavar="DUMP")
    p.set_defaults(func=cmd_info)
    return ap


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = build_parser().parse_args(argv)

    def show(message, category, filename, lineno, file=None, line=None) -> None:
        print(f"drumpost {args.command}: warning: {message}", file=sys.stderr)

    with warnings.catch_warnings():
        warnings.showwarning = show
        try:
            return int(args.func(args) or 0)
        except DrumpostError as exc:
            print(f"drumpost {args.command}: error: {exc}", file=sys.stderr)
            return 2
        except BrokenPipeError:  # output piped into head & co.
            sys.stderr.close()
            return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
