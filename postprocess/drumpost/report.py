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

import html
import sys
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from .animate import make_animation
from .errors import DrumpostError, OutputExistsError
from .forces import bridge_chains, build_networks, network_stats
from .geometry import DrumGeometry
from .outputs import write_csv
from .pairs import PairFrame, PairLayout, history_names_for, iter_pair_frames
from .particles import (GEOMETRY_COLUMNS, ParticleFrame, iter_particle_frames,
                        step_from_filename)
from .pattern import classify_pattern
from .plots import (composition_figure, force_distribution_figure, force_network_figure,
                    particle_figure, pattern_spectrum_figure, segregation_figure,
                    snapshot_grid_figure)
from .runfolder import RunFolder
from .runinfo import TimeAxis, parse_log
from .segregation import auto_cell, random_mix_reference, segregation_of_frame
from .series import CSV_COLUMNS, Series, segregation_series
from .species import SpeciesSpec
from .stages import Stages, detect_stages
from .validate import qualitative_checks

__all__ = ["ReportOptions", "make_report", "load_particle_frames", "SEED_TIMES"]

#: errors that leave an optional part of the report out (listed under "Not produced") instead
#: of stopping it; the segregation index itself is not optional
_OPTIONAL_ERRORS = (DrumpostError, ValueError, KeyError, IndexError)



def _why(exc: Exception) -> str:
    if isinstance(exc, DrumpostError):
        return str(exc)
    return f"unexpected {type(exc).__name__}: {exc} (please report it)"


#: snapshot times of the paper's Figs. 4, 5 and 9 (s)
SEED_TIMES = (120.0, 260.0, 340.0, 360.0)


@dataclass
class ReportOptions:
    species: SpeciesSpec = field(default_factory=SpeciesSpec)
    geometry: DrumGeometry = field(default_factory=DrumGeometry)
    radius_from_log: bool = False  # take each run's drum radius from its log when it has one
    cell: Optional[float] = 0.02  # None: drum diameter / 25 per run (the paper's ratio)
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


def load_particle_frames(paths: Sequence[Path], steps: Sequence[int]) -> Dict[int, ParticleFrame]:
    """Particle frames at the given steps (files re-read, only the wanted bodies parsed)."""
    from .dumpio import iter_text_frames
    from .particles import particle_frame_from_text, read_vtu_particles

    want = set(int(s) for s in steps)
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


def _pick_snapshots(series: Series, times: Optional[Sequence[float]]) -> List[int]:
    rows = [r for r in series.rows if r.get("S") not in (None, "")]  # frames with particles
    series = Series(series.label, rows)
    if not rows:
        return []
    steps = [int(r["step"]) for r in series.rows]
    t = series.array("time")
    if np.all(np.isfinite(t)) and t.size:
        targets = list(times) if times else [x for x in SEED_TIMES if t[0] <= x <= t[-1] + 1e-9]
        if targets:
            return sorted({steps[int(np.argmin(np.abs(t - x)))] for x in targets})
    if times:
        raise DrumpostError("snapshot times were given but the frames' times are unknown; "
                            "give --dt (and --rpm)")
    n = len(steps)
    return sorted({steps[int(round(q * (n - 1)))] for q in (0.0, 1 / 3, 2 / 3, 1.0)})


def _last_pair_frame(paths: Sequence[Path], layout: Optional[PairLayout],
                     computes, history=None) -> Optional[PairFrame]:
    """Last complete pair frame: the last file's last frame, or earlier files' if that file
    holds no complete frame (a run stopped while writing)."""
    for p in reversed(list(paths)):
        last = None
        for fr in iter_pair_frames([p], layout, computes, history):
            last = fr
        if last is not None:
            return last
    return None


def _fmt(v, nd: int = 4) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return "-" if not np.isfinite(v) else f"{v:.{nd}g}"
    return str(v)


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
    cell: float = 0.0
    geometry: Optional[DrumGeometry] = None
    panels: List[tuple] = field(default_factory=list)  # (frame, title) of the snapshots
    random_floor: Optional[Tuple[float, float]] = None


def _run_one(run: RunFolder, out: Path, o: ReportOptions, force: bool) -> _RunResult:
    L = run.label
    log = parse_log(run.log)
    ta = TimeAxis.build(o.dt, o.rpm, o.start_step, log)
    if o.radius_from_log and log.drum_diameter:
        o = replace(o, geometry=replace(o.geometry, radius=log.drum_diameter / 2))
    if o.cell is None:
        first = next(iter(iter_particle_frames(run.particles[:1], columns=GEOMETRY_COLUMNS)),
                     None)
        o = replace(o, cell=auto_cell(o.geometry, first))
    series = segregation_series(run.particles, L, o.species, o.geometry, o.cell, o.origin, ta,
                                progress=o.progress)
    write_csv(out / f"segregation_{L}.csv", series.rows, CSV_COLUMNS, force)
    x, _ = series.x()
    st = detect_stages(x, series.array("S"))
    res = _RunResult(L, series, st, time_source=(
        f"dt = {ta.dt} s" if ta.dt else "no time step known") + (
        f", {ta.rpm:g} rpm" if ta.rpm else ", rotation rate unknown"))
    res.radius = o.geometry.radius
    res.cell = o.cell
    res.geometry = o.geometry
    if 2 * o.geometry.radius / o.cell < 10:
        res.problems.append(
            f"only {2 * o.geometry.radius / o.cell:.1f} segregation cells across the drum "
            f"(diameter {2e3 * o.geometry.radius:g} mm, cell {o.cell * 1e3:g} mm): S is coarse; "
            "for a small preset consider --cell auto")
    snaps = _pick_snapshots(series, o.times)
    last_step = int(series.rows[-1]["step"])
    pair_frame = None
    if run.pairs:
        try:
            pair_frame = _last_pair_frame(run.pairs, o.layout, log.pair_computes,
                                          history_names_for(log.pair_models))
        except _OPTIONAL_ERRORS as exc:
            res.problems.append(f"pair dump: {_why(exc)}")
    want = set(snaps) | {last_step}
    if pair_frame is not None:
        want.add(pair_frame.step)
    frames = load_particle_frames(run.particles, sorted(want))
    t_of = {int(r["step"]): r for r in series.rows}
    for s in snaps:
        if s not in frames:
            continue
        r = t_of.get(s, {})
        when = f"t = {float(r['time']):.1f} s" if r.get("time") not in (None, "") else f"step {s}"
        if r.get("revolutions") not in (None, ""):
            when += f" ({float(r['revolutions']):.2f} rev)"
        name = f"snapshot_{L}_{s}.png"
        s_txt = f"S = {float(r['S']):.3f}" if r.get("S") not in (None, "") else "no particles"
        particle_figure(frames[s], o.species, o.geometry, f"{L}: {when}, {s_txt}",
                        _target(out / name, force), dpi=o.dpi)
        res.figures.append((f"{L}, {when}", name))
        res.panels.append((frames[s], f"{L}: {when}\n{s_txt}"))
    final = frames.get(last_step)
    if final is not None and final.radius is not None and final.n:
        d_max = 2 * float(final.radius.max())
        if o.cell < 2 * d_max:
            res.problems.append(
                f"segregation cell {o.cell * 1e3:.3g} mm is below 2 large-particle diameters "
                f"({2e3 * d_max:.3g} mm): cells hold few particles and S is dominated by "
                "counting noise (compare with 'S of a random mix')")
    if final is not None:
        cs = segregation_of_frame(final, o.species, o.geometry, o.cell, o.origin)
        name = f"composition_{L}.png"
        composition_figure(cs, o.geometry, f"{L}: final local composition, S = {cs.index():.3f}",
                           _target(out / name, force), dpi=o.dpi)
        res.figures.append((f"{L}, local composition of the final frame (segregation cells)",
                            name))
        res.random_floor = random_mix_reference(final, o.species, o.geometry, o.cell, o.origin)
        try:
            pr = classify_pattern(final, o.species, o.geometry)
            res.pattern = {"label": L, "step": last_step, **pr.as_dict(),
                           "spectrum": pr.spectrum}
        except _OPTIONAL_ERRORS as exc:
            res.problems.append(f"pattern: {_why(exc)}")
    if pair_frame is not None:
        try:
            pf = frames.get(pair_frame.step, final)
            net = build_networks(pair_frame, pf, o.geometry, o.bridge_column)
            if run.bridges:
                bf = _last_pair_frame(run.bridges, o.layout, log.pair_computes,
                                      history_names_for(log.pair_models))
                if bf is not None:
                    net.bridges = bridge_chains(bf, pf, o.geometry, o.bridge_column)
                    net.bridges_complete = True
            stats = network_stats(net, pf, o.species)
            stats["label"] = L
            res.force_stats.append(stats)
            for kind, ch in (("contacts", net.contacts), ("bridges", net.bridges)):
                if kind == "bridges" and ch.n == 0:
                    continue
                name = f"{kind}_{L}.png"
                title = (f"{L}: {'contact' if kind == 'contacts' else 'liquid-bridge'} force "
                         f"chains, step {pair_frame.step}")
                force_network_figure(ch, o.geometry, title, _target(out / name, force),
                                     cmap="inferno_r" if kind == "contacts" else "viridis_r",
                                     dpi=max(o.dpi, 170))
                res.figures.append((title, name))
                res.force_series.append({"label": f"{L} {kind}", "force": ch.force,
                                         "ls": "-" if kind == "contacts" else "--"})
        except _OPTIONAL_ERRORS as exc:
            res.problems.append(f"force network: {_why(exc)}")
    elif not run.pairs:
        res.problems.append("no pair dumps found: no force networks")
    elif not any(p.startswith("pair dump") for p in res.problems):
        res.problems.append("no complete pair frame in the pair dumps: no force networks")
    if o.animation:
        name = f"animation_{L}.gif"
        try:
            make_animation(run.particles, _target(out / name, force), o.species, o.geometry, ta,
                           fps=o.fps, title=L, cell=o.cell, progress=o.progress)
            res.figures.append((f"{L}, animation of the run", name))
        except _OPTIONAL_ERRORS as exc:
            res.problems.append(f"animation: {_why(exc)}")
    return res


def _target(p: Path, force: bool) -> Path:
    if p.exists() and not force:
        raise OutputExistsError(f"{p} exists; not overwriting it (use --force to overwrite)")
    return p


def make_report(runs: Sequence[RunFolder], out: Path, options: ReportOptions = ReportOptions(),
                force: bool = False) -> Path:
    """Write the report folder; returns the path of summary.md."""
    out = Path(out)
    if out.exists() and any(out.iterdir()) and not force:
        raise OutputExistsError(f"report folder {out} exists and is not empty; not overwriting "
                                "(use --force)")
    out.mkdir(parents=True, exist_ok=True)
    labels = [r.label for r in runs]
    if len(set(labels)) != len(labels):
        raise DrumpostError(f"run labels must differ, got {labels}; use --labels")
    results = [_run_one(r, out, options, force) for r in runs]
    figs: List[Tuple[str, str]] = []
    curves = []
    for res in results:
        x, xl = res.series.x()
        curves.append({"label": res.label, "x": x, "S": res.series.array("S"), "xlabel": xl})
    xlabel = curves[0]["xlabel"] if len({c["xlabel"] for c in curves}) == 1 else "x"
    segregation_figure(curves, _target(out / "segregation.png", force), xlabel=xlabel,
                       stages=[r.stages for r in results], dpi=options.dpi)
    figs.append(("Segregation index S (Gao et al. 2011, Eq. 5-7); dashed: end of fast mixing, dotted: start "
                 "of steady state, band: plateau +/- tolerance", "segregation.png"))
    with_panels = [r for r in results if r.panels]
    if with_panels:
        snapshot_grid_figure([r.panels for r in with_panels], options.species,
                             [r.geometry for r in with_panels],
                             _target(out / "snapshots.png", force))
        figs.append(("Cross-sections of all runs at the snapshot times (as the paper's Figs. 4, 5)",
                     "snapshots.png"))
        for r in with_panels:
            r.panels = []  # release the frames
    st_rows = [{"label": r.label, **r.stages.as_dict()} for r in results if r.stages]
    if st_rows:
        write_csv(out / "stages.csv", st_rows, list(st_rows[0]), force)
    pats = [r.pattern for r in results if r.pattern]
    if pats:
        cols = [c for c in pats[0] if c != "spectrum"]
        write_csv(out / "pattern.csv", pats, cols, force)
        pattern_spectrum_figure(pats, _target(out / "pattern_spectrum.png", force))
        figs.append(("Angular spectrum of the large-particle fraction on rings (pattern rule); "
                     "dotted: 4 x noise", "pattern_spectrum.png"))
    fstats = [s for r in results for s in r.force_stats]
    if fstats:
        cols = ["label"] + sorted({k for s in fstats for k in s} - {"label"})
        write_csv(out / "force_stats.csv", fstats, cols, force)
        force_distribution_figure([s for r in results for s in r.force_series],
                                  _target(out / "force_distribution.png", force))
        figs.append(("Distribution of f/<f> (contacts solid, bridges dashed)",
                     "force_distribution.png"))
    checks = qualitative_checks([r.series for r in results], stages=[r.stages for r in results])
    write_csv(out / "checks.csv", [c.as_dict() for c in checks],
              ["check", "run", "result", "value", "criterion"], force)
    return _write_summary(out, results, figs, checks, fstats, pats, options, force)


def _write_summary(out: Path, results: List[_RunResult], figs, checks, fstats, pats,
                   o: ReportOptions, force: bool) -> Path:
    from . import __version__
    md: List[str] = ["# drumpost report", "",
                     f"Made by drumpost {__version__}: `drumpost {' '.join(sys.argv[1:])}`"
                     if Path(sys.argv[0]).name == "drumpost" else
                     f"Made by drumpost {__version__}.", ""]
    md.append(f"Runs: {', '.join(r.label for r in results)}. Segregation cells "
              + ", ".join(f"{r.cell * 1e3:.3g} mm ({r.label})" for r in results)
              + f"; species by {o.species.by}"
              + (f" (tracked: {o.species.tracked})" if o.species.by == "radius" else
                 f" (tracked types {sorted(o.species.types)})")
              + f"; drum axis {o.geometry.axis}, inner radius "
              + ", ".join(f"{r.radius * 1e3:g} mm ({r.label})" for r in results) + ".")
    md += ["", "## Segregation index", "",
           "| run | frames | time/rev source | S first | S last | plateau S_ss | end of fast "
           "mixing | steady from | steady reached | S of a random mix |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        S = r.series.array("S")
        st = r.stages
        unit = {"revolutions": " rev", "time (s)": " s", "step": " steps"}[r.series.x()[1]]
        md.append(f"| {r.label} | {S.size} | {r.time_source} | {_fmt(float(S[0]))} | "
                  f"{_fmt(float(S[-1]))} | {_fmt(st.S_steady if st else None)} | "
                  f"{_fmt(st.x_fast_end if st else None)}{unit if st else ''} | "
                  f"{_fmt(st.x_steady_start if st else None)}{unit if st else ''} | "
                  f"{'yes' if st and st.steady_reached else 'no'} | "
                  + (f"{r.random_floor[0]:.4f} +/- {r.random_floor[1]:.4f}" if r.random_floor
                     else "-") + " |")
    md += ["", "(S of a random mix: the species of the final frame's particles randomly permuted "
           "over the same positions, 20 samples -- the floor S approaches for perfect mixing "
           "with these cells.)"]
    if pats:
        md += ["", "## Final pattern", "", "| run | pattern | petals | dominant mode amplitude |"
               " noise | core contrast |", "|---|---|---|---|---|---|"]
        for p in pats:
            md.append(f"| {p['label']} | {p['pattern']} | {p['n_petals']} | "
                      f"{_fmt(p['dominant_amplitude'], 3)} | {_fmt(p['noise_amplitude'], 3)} | "
                      f"{_fmt(p['core_contrast'], 3)} |")
    if fstats:
        md += ["", "## Force networks (last pair frame)", "",
               "| run | step | contacts | Z | LL / SS / LS | <f_contact> (N) | bridges | "
               "bridges per particle |", "|---|---|---|---|---|---|---|---|"]
        for s in fstats:
            shares = " / ".join(_fmt(s.get(k), 3) for k in ("share_LL", "share_SS", "share_LS"))
            bpp = _fmt(s.get("bridges_per_particle"), 3)
            if not s.get("bridges_complete"):
                bpp += " (non-touching only)"
            if "mean_bridge_count" in s:
                bpp += f"; column {s['bridge_count_column']}: {_fmt(s['mean_bridge_count'], 3)}"
            md.append(f"| {s['label']} | {s['step']} | {s['n_contacts']} | "
                      f"{_fmt(s['coordination_number'], 3)} | {shares} | "
                      f"{_fmt(s['mean_contact_force'], 3)} | {s['n_bridges']} | {bpp} |")
    md += ["", "## The paper's qualitative findings", "", "| check | run | result | value | criterion |",
           "|---|---|---|---|---|"]
    for c in checks:
        d = c.as_dict()
        md.append(f"| {d['check']} | {d['run']} | {d['result']} | {d['value']} | "
                  f"{d['criterion']} |")
    problems = [(r.label, p) for r in results for p in r.problems]
    if problems:
        md += ["", "## Not produced", ""] + [f"- {lab}: {p}" for lab, p in problems]
    md += ["", "## Figures", ""]
    allfigs = figs + [f for r in results for f in r.figures]
    for cap, name in allfigs:
        md += [f"### {cap}", "", f"![{cap}]({name})", ""]
    md_path = _target(out / "summary.md", force)
    md_path.write_text("\n".join(md) + "\n")
    _write_html(out, md, allfigs, force)
    for lab, p in problems:
        print(f"drumpost report: {lab}: {p}", file=sys.stderr)
    return md_path


def _write_html(out: Path, md: List[str], figs, force: bool) -> None:
    body: List[str] = []
    in_table = False
    for line in md:
        if line.startswith("|"):
            cells = [html.escape(c.strip()) for c in line.strip("|").split("|")]
            if set("".join(cells)) <= {"-"}:
                continue
            if not in_table:
                body.append("<table>")
                in_table = True
                body.append("<tr>" + "".join(f"<th>{c}</th>" for c in cells) + "</tr>")
            else:
                body.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
            continue
        if in_table:
            body.append("</table>")
            in_table = False
        if line.startswith("!["):
            cap, name = line[2:].split("](")
            body.append(f'<figure><img src="{html.escape(name[:-1])}" alt="{html.escape(cap)}">'
                        f"</figure>")
        elif line.startswith("### "):
            body.append(f"<h3>{html.escape(line[4:])}</h3>")
        elif line.startswith("## "):
            body.append(f"<h2>{html.escape(line[3:])}</h2>")
        elif line.startswith("# "):
            body.append(f"<h1>{html.escape(line[2:])}</h1>")
        elif line.startswith("- "):
            body.append(f"<p>&bull; {html.escape(line[2:])}</p>")
        elif line:
            body.append(f"<p>{html.escape(line)}</p>")
    if in_table:
        body.append("</table>")
    style = ("body{font-family:sans-serif;max-width:1000px;margin:auto;padding:1em}"
             "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px}"
             "img{max-width:100%}")
    page = (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>drumpost report</title>"
            f"<style>{style}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n")
    _target(out / "summary.html", force).write_text(page)
