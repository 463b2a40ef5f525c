"""``drumpost report``: one or more run folders -> a folder of figures, CSVs and a summary.

Per run (label L): ``segregation_L.csv``, snapshots ``snapshot_L_<step>.png``, final local
composition ``composition_L.png``, force networks of the last pair frame
``contacts_L.png`` / ``bridges_L.png`` and optionally ``animation_L.gif``. For all runs together:
``segregation.png`` (overlay with stage marks), ``stages.csv``, ``pattern.csv``,
``pattern_spectrum.png``, ``force_stats.csv``, ``force_distribution.png``, ``checks.csv`` and
``summary.md`` + ``summary.html``. A part that cannot be made (no pair dumps, a missing column)
is listed in the summary with the reason; the other parts are still made.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .animate import make_animation
from .errors import DrumpostError
from .findings import Group, GroupFindings, paper_checks
from .forces import bridge_chains, build_networks, network_stats
from .frames import first_frame, load_particle_frames
from .geometry import DrumGeometry
from .outputs import check_writable, staged_folder, write_csv
from .pairs import PairFrame, PairLayout, history_names_for, iter_pair_frames
from .particles import ParticleFrame
from .pattern import classify_pattern
from .plots import (
    composition_figure,
    force_distribution_figure,
    force_network_figure,
    particle_figure,
    pattern_spectrum_figure,
    segregation_figure,
    snapshot_grid_figure,
)
from .progress import Progress
from .report_groups import (
    FIGURE_CAPTION,
    MEMBER_COLUMNS,
    PLATEAU_COLUMNS,
    group_curves,
    md_members,
    md_plateaus,
    member_rows,
    plateau_rows,
)
from .runfolder import RunFolder
from .runinfo import LogInfo, TimeAxis
from .runmeta import output_schedule, resolve_radius, run_log
from .segregation import (
    PAPER_CELL,
    auto_cell,
    random_mix_reference,
    resolve_cell,
    segregation_of_frame,
)
from .series import CSV_COLUMNS, Series, segregation_series
from .species import SpeciesSpec
from .stages import Stages, detect_stages
from .summary import write_summary

__all__ = ["PAPER_TIMES", "ReportOptions", "make_report"]

#: errors that leave an optional part of the report out (listed under "Not produced") instead
#: of stopping it; the segregation index itself is not optional
_OPTIONAL_ERRORS = (DrumpostError, ValueError, KeyError, IndexError)


def _why(exc: Exception) -> str:
    if isinstance(exc, DrumpostError):
        return str(exc)
    return f"unexpected {type(exc).__name__}: {exc} (please report it)"


#: snapshot times of the paper's Figs. 4, 5 and 9 (s)
PAPER_TIMES = (120.0, 260.0, 340.0, 360.0)


@dataclass
class ReportOptions:
    species: SpeciesSpec = field(default_factory=SpeciesSpec)
    geometry: DrumGeometry = field(default_factory=DrumGeometry)
    # True: each run's drum radius from its log or run.params, else inferred from its particles
    # (with a warning); False: geometry.radius
    radius_from_log: bool = True
    radius_source: str = ""  # set per run: where its radius comes from
    cell_auto: Optional[float] = None  # set per run: the cell --cell auto gives
    cell: Optional[float] = PAPER_CELL  # None: --cell auto, per run
    command: Optional[str] = None  # the command line, quoted in the summary
    cell_default: bool = False  # the cell is the default, not given (said in errors)
    origin: Tuple[float, float] = (0.0, 0.0)
    dt: Optional[float] = None
    rpm: Optional[float] = None
    start_step: int = 0
    times: Optional[Sequence[float]] = None
    layout: Optional[PairLayout] = None
    bridge_column: Optional[str] = None
    animation: bool = False
    fps: float = 5.0
    progress: bool = True
    dpi: int = 150


def _pick_snapshots(series: Series, times: Optional[Sequence[float]]) -> List[int]:
    rows = [r for r in series.rows if r.get("S") not in (None, "")]  # frames with particles
    series = Series(series.label, rows)
    if not rows:
        return []
    steps = [int(r["step"]) for r in series.rows]
    t = series.array("time")
    if np.all(np.isfinite(t)) and t.size:
        targets = list(times) if times else [x for x in PAPER_TIMES if t[0] <= x <= t[-1] + 1e-9]
        if targets:
            return sorted({steps[int(np.argmin(np.abs(t - x)))] for x in targets})
    if times:
        raise DrumpostError(
            "snapshot times were given but the frames' times are unknown; give --dt (and --rpm)"
        )
    n = len(steps)
    return sorted({steps[int(round(q * (n - 1)))] for q in (0.0, 1 / 3, 2 / 3, 1.0)})


def _last_pair_frame(
    paths: Sequence[Path], layout: Optional[PairLayout], computes, history=None
) -> Optional[PairFrame]:
    """Last complete pair frame: the last file's last frame, or earlier files' if that file
    holds no complete frame (a run stopped while writing)."""
    for p in reversed(list(paths)):
        last = None
        for fr in iter_pair_frames([p], layout, computes, history):
            last = fr
        if last is not None:
            return last
    return None


@dataclass
class _RunResult:
    label: str
    series: Series
    stages: Optional[Stages]
    figures: List[Tuple[str, str]] = field(default_factory=list)  # (caption, file)
    pattern: Optional[Dict] = None
    force_stats: List[Dict] = field(default_factory=list)
    force_series: List[Dict] = field(default_factory=list)
    problems: List[str] = field(default_factory=list)
    time_source: str = ""
    radius: float = 0.0
    radius_source: str = ""
    cell: float = 0.0
    geometry: Optional[DrumGeometry] = None
    panels: List[tuple] = field(default_factory=list)  # (frame, title) of the snapshots
    random_floor: Optional[Tuple[float, float]] = None


def _prepare(run: RunFolder, o: ReportOptions):
    """The run's log (completed from run.params), time axis, output schedule and the options
    with its drum radius and cell resolved."""
    log, params = run_log(run.log, run.root)
    ta = TimeAxis.build(o.dt, o.rpm, o.start_step, log)
    explicit = None if o.radius_from_log else o.geometry.radius
    radius, source = resolve_radius(explicit, log, params, run.particles, o.geometry)
    o = replace(o, geometry=replace(o.geometry, radius=radius), radius_source=source)
    first = first_frame(run.particles)
    cell = resolve_cell(o.cell, o.geometry, first, o.species, default=o.cell_default)
    o = replace(o, cell=cell, cell_auto=auto_cell(o.geometry, first))
    return log, ta, output_schedule(log, params, run.particles, run.root), o


def _segregation(
    run: RunFolder, out: Path, o: ReportOptions, ta: TimeAxis, schedule, force: bool
) -> _RunResult:
    """S(t) of the run, its CSV and stages; the result record the other parts add to."""
    L = run.label
    series = segregation_series(
        run.particles,
        L,
        o.species,
        o.geometry,
        o.cell,
        o.origin,
        ta,
        progress=o.progress,
        schedule=schedule,
    )
    write_csv(out / f"segregation_{L}.csv", series.rows, CSV_COLUMNS, force)
    x, _ = series.x()
    res = _RunResult(
        L,
        series,
        detect_stages(x, series.array("S")),
        time_source=(f"dt = {ta.dt:.4g} s" if ta.dt else "no time step known")
        + (f", {ta.rpm:g} rpm" if ta.rpm else ", rotation rate unknown"),
    )
    res.radius = o.geometry.radius
    res.radius_source = o.radius_source
    res.cell = o.cell
    res.geometry = o.geometry
    if 2 * o.geometry.radius / o.cell < 10:
        res.problems.append(
            f"only {2 * o.geometry.radius / o.cell:.1f} segregation cells across the drum "
            f"(diameter {2e3 * o.geometry.radius:g} mm, cell {o.cell * 1e3:g} mm): S is coarse; "
            + (
                f"--cell auto gives {o.cell_auto * 1e3:.3g} mm cells here"
                if o.cell_auto and o.cell_auto < 0.999 * o.cell
                else "cells of two large-particle diameters "
                "(what --cell auto keeps at least) hold few particles; a smaller --cell gives more "
                "cells with more counting noise"
            )
        )
    return res


def _distinct(values: Sequence[Optional[float]], decimals: int) -> List[str]:
    """Values formatted with the fewest decimals (at least ``decimals``, at most 6) that keep
    distinct values distinct, so two frames never get the same label."""
    known = [v for v in values if v is not None]
    d = decimals
    while d < 6 and len({f"{v:.{d}f}" for v in known}) < len(set(known)):
        d += 1
    return ["" if v is None else f"{v:.{d}f}" for v in values]


def _when_labels(rows: Sequence[Dict], steps: Sequence[int]) -> List[str]:
    """``t = 4.0 s (0.07 rev)`` per snapshot step, distinct for distinct frames; ``step N``
    where the time is unknown."""

    def val(r, key):
        return None if r.get(key) in (None, "") else float(r[key])

    t = _distinct([val(r, "time") for r in rows], 1)
    rev = _distinct([val(r, "revolutions") for r in rows], 2)
    return [
        (f"t = {tt} s" if tt else f"step {s}") + (f" ({rr} rev)" if rr else "")
        for s, tt, rr in zip(steps, t, rev)
    ]


def _snapshots(
    res: _RunResult,
    frames: Dict[int, ParticleFrame],
    snaps: Sequence[int],
    out: Path,
    o: ReportOptions,
    force: bool,
    bar: Progress,
) -> None:
    L = res.label
    t_of = {int(r["step"]): r for r in res.series.rows}
    steps = [s for s in snaps if s in frames]
    rows = [t_of.get(s, {}) for s in steps]
    for s, r, when in zip(steps, rows, _when_labels(rows, steps)):
        name = f"snapshot_{L}_{s}.png"
        s_txt = f"S = {float(r['S']):.3f}" if r.get("S") not in (None, "") else "no particles"
        particle_figure(
            frames[s],
            o.species,
            o.geometry,
            f"{L}: {when}\n{s_txt}",
            check_writable(out / name, force),
            dpi=o.dpi,
        )
        res.figures.append((f"{L}, {when}", name))
        bar.update()
        res.panels.append((frames[s], f"{L}\n{when}\n{s_txt}"))


def _final_frame(
    res: _RunResult,
    final: ParticleFrame,
    out: Path,
    o: ReportOptions,
    force: bool,
    bar: Progress,
) -> None:
    """Composition map, random-mix floor and pattern of the last frame."""
    L = res.label
    if final.radius is not None and final.n:
        d_max = 2 * float(final.radius.max())
        if o.cell < 2 * d_max:
            res.problems.append(
                f"segregation cell {o.cell * 1e3:.3g} mm is below 2 large-particle diameters "
                f"({2e3 * d_max:.3g} mm): cells hold few particles and S is dominated by "
                "counting noise (compare with 'S of a random mix')"
            )
    cs = segregation_of_frame(final, o.species, o.geometry, o.cell, o.origin)
    name = f"composition_{L}.png"
    composition_figure(
        cs,
        o.geometry,
        f"{L}: final local composition, S = {cs.index():.3f}",
        check_writable(out / name, force),
        dpi=o.dpi,
        tracked=o.species.tracked_label(),
    )
    res.figures.append((f"{L}, local composition of the final frame (segregation cells)", name))
    bar.update()
    res.random_floor = random_mix_reference(final, o.species, o.geometry, o.cell, o.origin)
    try:
        pr = classify_pattern(final, o.species, o.geometry)
        res.pattern = {"label": L, "step": final.step, **pr.as_dict(), "spectrum": pr.spectrum}
    except _OPTIONAL_ERRORS as exc:
        res.problems.append(f"pattern: {_why(exc)}")


def _force_networks(
    res: _RunResult,
    run: RunFolder,
    pair_frame: PairFrame,
    particles: Optional[ParticleFrame],
    log: LogInfo,
    out: Path,
    o: ReportOptions,
    force: bool,
    bar: Progress,
) -> None:
    L = res.label
    net = build_networks(pair_frame, particles, o.geometry, o.bridge_column)
    if run.bridges:
        bf = _last_pair_frame(
            run.bridges, o.layout, log.pair_computes, history_names_for(log.pair_models)
        )
        if bf is not None:
            net.bridges = bridge_chains(bf, particles, o.geometry, o.bridge_column)
            net.bridges_complete = True
    stats = network_stats(net, particles, o.species)
    stats["label"] = L
    res.force_stats.append(stats)
    for kind, ch in (("contacts", net.contacts), ("bridges", net.bridges)):
        if kind == "bridges" and ch.n == 0:
            continue
        name = f"{kind}_{L}.png"
        title = (
            f"{L}: {'contact' if kind == 'contacts' else 'liquid-bridge'} force "
            f"chains, step {pair_frame.step}"
        )
        force_network_figure(
            ch,
            o.geometry,
            title,
            check_writable(out / name, force),
            cmap="inferno_r" if kind == "contacts" else "viridis_r",
            dpi=max(o.dpi, 170),
        )
        res.figures.append((title, name))
        bar.update()
        res.force_series.append(
            {"label": f"{L} {kind}", "force": ch.force, "ls": "-" if kind == "contacts" else "--"}
        )


def _pair_frame(
    res: _RunResult, run: RunFolder, log: LogInfo, o: ReportOptions
) -> Optional[PairFrame]:
    if not run.pairs:
        res.problems.append("no pair dumps found: no force networks")
        return None
    try:
        pf = _last_pair_frame(
            run.pairs, o.layout, log.pair_computes, history_names_for(log.pair_models)
        )
    except _OPTIONAL_ERRORS as exc:
        res.problems.append(f"pair dump: {_why(exc)}")
        return None
    if pf is None:
        res.problems.append("no complete pair frame in the pair dumps: no force networks")
    return pf


def _run_one(run: RunFolder, out: Path, o: ReportOptions, force: bool) -> _RunResult:
    log, ta, schedule, o = _prepare(run, o)
    res = _segregation(run, out, o, ta, schedule, force)
    snaps = _pick_snapshots(res.series, o.times)
    last_step = int(res.series.rows[-1]["step"])
    pair_frame = _pair_frame(res, run, log, o)
    want = set(snaps) | {last_step}
    if pair_frame is not None:
        want.add(pair_frame.step)
    frames = load_particle_frames(run.particles, sorted(want))
    final = frames.get(last_step)
    total = (
        len([s for s in snaps if s in frames]) + (final is not None) + 2 * (pair_frame is not None)
    )
    with Progress(total, f"pictures {run.label}", "pictures", enabled=o.progress) as bar:
        _snapshots(res, frames, snaps, out, o, force, bar)
        if final is not None:
            _final_frame(res, final, out, o, force, bar)
        if pair_frame is not None:
            try:
                pf = frames.get(pair_frame.step, final)
                _force_networks(res, run, pair_frame, pf, log, out, o, force, bar)
            except _OPTIONAL_ERRORS as exc:
                res.problems.append(f"force network: {_why(exc)}")
    if o.animation:
        L = run.label
        name = f"animation_{L}.gif"
        try:
            make_animation(
                run.particles,
                check_writable(out / name, force),
                o.species,
                o.geometry,
                ta,
                fps=o.fps,
                title=L,
                cell=o.cell,
                progress=o.progress,
            )
            res.figures.append((f"{L}, animation of the run", name))
        except _OPTIONAL_ERRORS as exc:
            res.problems.append(f"animation: {_why(exc)}")
    return res


def _segregation_overlay(
    found: Sequence[GroupFindings],
    xlabel: str,
    out: Path,
    o: ReportOptions,
    force: bool,
    floors: Dict[str, Tuple[float, float]],
) -> Tuple[str, str]:
    curves, stages = group_curves(found)
    for g, cur in zip(found, curves):  # random-mix floor: of the run, or the members' mean
        fl = [floors[m.label] for m in g.members if m.label in floors]
        if fl and len(fl) == len(g.members):
            cur["floor"] = (float(np.mean([f[0] for f in fl])), float(np.mean([f[1] for f in fl])))
    segregation_figure(
        curves,
        check_writable(out / "segregation.png", force),
        xlabel=xlabel,
        stages=stages,
        dpi=o.dpi,
    )
    return FIGURE_CAPTION, "segregation.png"


def _check_groups(labels: Sequence[str], groups) -> None:
    """Every group names known runs, each run is in one group at most, labels differ."""
    used: List[str] = []
    for label, members in groups or []:
        missing = [m for m in members if m not in labels]
        if not members or missing:
            raise DrumpostError(
                f"group {label!r}: "
                + (f"no run labelled {missing} (runs: {list(labels)})" if missing else "no runs")
            )
        again = [m for m in members if m in used]
        if again:
            raise DrumpostError(f"group {label!r}: runs {again} are already in another group")
        used += list(members)
    names = [g for g, _ in groups or []] + [r for r in labels if r not in used]
    if len(set(names)) != len(names):
        raise DrumpostError(f"group and run labels must differ, got {names}")


def _groups(results: List[_RunResult], groups) -> List[Group]:
    """Findings groups from (label, member labels); runs in no group are groups of one."""
    by = {r.label: r for r in results}
    out = []
    for label, members in groups or []:
        rs = [by[m] for m in members]
        out.append(Group(label, [r.series for r in rs], [r.stages for r in rs]))
    used = {m for _, members in groups or [] for m in members}
    return out + [Group(r.label, [r.series], [r.stages]) for r in results if r.label not in used]


def _snapshot_grid(
    results: List[_RunResult], out: Path, o: ReportOptions, force: bool
) -> List[Tuple[str, str]]:
    with_panels = [r for r in results if r.panels]
    if not with_panels:
        return []
    snapshot_grid_figure(
        [r.panels for r in with_panels],
        o.species,
        [r.geometry for r in with_panels],
        check_writable(out / "snapshots.png", force),
    )
    for r in with_panels:
        r.panels = []  # release the frames
    return [
        (
            "Cross-sections of all runs at the snapshot times (as the paper's Figs. 4, 5)",
            "snapshots.png",
        )
    ]


def _tables(results: List[_RunResult], out: Path, force: bool):
    """stages.csv, pattern.csv + spectrum, force_stats.csv + distribution; their figures."""
    figs: List[Tuple[str, str]] = []
    st_rows = [{"label": r.label, **r.stages.as_dict()} for r in results if r.stages]
    if st_rows:
        write_csv(out / "stages.csv", st_rows, list(st_rows[0]), force)
    pats = [r.pattern for r in results if r.pattern]
    if pats:
        write_csv(out / "pattern.csv", pats, [c for c in pats[0] if c != "spectrum"], force)
        pattern_spectrum_figure(pats, check_writable(out / "pattern_spectrum.png", force))
        figs.append(
            (
                "Angular spectrum of the large-particle fraction on rings (pattern rule); "
                "dotted: 4 x noise",
                "pattern_spectrum.png",
            )
        )
    fstats = [s for r in results for s in r.force_stats]
    if fstats:
        cols = ["label", *sorted({k for s in fstats for k in s} - {"label"})]
        write_csv(out / "force_stats.csv", fstats, cols, force)
        force_distribution_figure(
            [s for r in results for s in r.force_series],
            check_writable(out / "force_distribution.png", force),
        )
        figs.append(
            ("Distribution of f/<f> (contacts solid, bridges dashed)", "force_distribution.png")
        )
    return figs, pats, fstats


def make_report(
    runs: Sequence[RunFolder],
    out: Path,
    options: Optional[ReportOptions] = None,
    force: bool = False,
    groups: Optional[Sequence[Tuple[str, Sequence[str]]]] = None,
) -> Path:
    """Write the report folder; returns the path of summary.md. ``groups``: (label, run labels)
    of ensembles (members: same case and setting, other insertion seeds); runs in no group are
    reported alone. The report is written into a temporary folder beside ``out`` and moved
    into place at the end: a failed report leaves nothing, and ``force`` replaces a previous
    report folder as a whole."""
    options = options or ReportOptions()
    out = Path(out)
    labels = [r.label for r in runs]
    if len(set(labels)) != len(labels):
        raise DrumpostError(f"run labels must differ, got {labels}; use --labels")
    _check_groups(labels, groups)
    with staged_folder(out, force, "summary.md") as tmp:
        _write_report(runs, tmp, options, groups)
    return out / "summary.md"


def _write_report(
    runs: Sequence[RunFolder], out: Path, options: ReportOptions, groups=None
) -> None:
    force = False  # a fresh folder
    results = [_run_one(r, out, options, force) for r in runs]
    found, checks = paper_checks(_groups(results, groups))
    xls = {r.series.x()[1] for r in results}
    xlabel = xls.pop() if len(xls) == 1 else "x"
    floors = {r.label: r.random_floor for r in results if r.random_floor}
    figs = [_segregation_overlay(found, xlabel, out, options, force, floors)]
    figs += _snapshot_grid(results, out, options, force)
    more, pats, fstats = _tables(results, out, force)
    figs += more
    write_csv(
        out / "checks.csv",
        [c.as_dict() for c in checks],
        ["check", "run", "result", "value", "criterion"],
        force,
    )
    write_csv(out / "plateaus.csv", plateau_rows(found), PLATEAU_COLUMNS, force)
    patterns = {p["label"]: p["pattern"] for p in pats}
    if any(g.ensemble for g in found):
        write_csv(out / "members.csv", member_rows(found, patterns), MEMBER_COLUMNS, force)
    unit = {"revolutions": "rev", "time (s)": "s", "step": "steps"}.get(xlabel, "")
    groups_md = md_plateaus(found, unit) + md_members(found, patterns)
    write_summary(out, results, figs, checks, fstats, pats, options, force, groups_md)
