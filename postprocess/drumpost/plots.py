"""Figures: S(t) curves, particle cross-sections, local-composition maps, force chains.

All lengths are shown in mm in the drum cross-section (x to the right, z up for the default axis),
with the drum wall drawn. Colours: large particles dark, small light (as in the paper's Figs. 4, 5);
force chains coloured by f/<f> with a perceptually uniform map and widths growing with force.
Figures are plain ``matplotlib.figure.Figure`` objects (no pyplot, no backend switch), so the
functions work in scripts, notebooks and headless runs alike.
"""

from __future__ import annotations

from pathlib import Path
from typing import Dict, List, Optional, Sequence

import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.colors import Normalize, to_rgba_array
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Patch

from .forces import Chains, force_histogram
from .geometry import DrumGeometry
from .particles import ParticleFrame
from .segregation import CellStats
from .species import SpeciesSpec

LARGE_COLOUR = "#243b5a"
SMALL_COLOUR = "#f0c75e"
RUN_COLOURS = {"dry": "#d95f02", "wet": "#1b7fbd"}
_CYCLE = ["#d95f02", "#1b7fbd", "#7570b3", "#1b9e77", "#e7298a", "#66a61e", "#a6761d"]


def run_colour(label: str, k: int) -> str:
    low = label.lower()
    for key, col in RUN_COLOURS.items():
        if key in low:
            return col
    return _CYCLE[k % len(_CYCLE)]


def draw_drum(ax, geometry: DrumGeometry, pad: float = 0.04) -> None:
    """Drum wall (radius R, in mm), equal aspect, axis labels."""
    R = geometry.radius * 1e3
    ax.add_patch(Circle((0, 0), R, fill=False, lw=2.0, ec="#444444", zorder=5))
    ax.plot([0], [0], marker="+", color="#888888", ms=6, zorder=6)
    lim = R * (1 + pad)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    h, v = geometry.plane_names
    ax.set_xlabel(f"{h} (mm)")
    ax.set_ylabel(f"{v} (mm)")


def draw_particles(
    ax,
    frame: ParticleFrame,
    species: SpeciesSpec,
    geometry: DrumGeometry,
    alpha: float = 1.0,
    values: Optional[np.ndarray] = None,
    cmap: Optional[str] = None,
    norm: Optional[Normalize] = None,
) -> Optional[EllipseCollection]:
    """Particles as true-size circles, the ones nearest the viewer (smallest axial coord) on top,
    coloured by species, or by ``values`` (one per particle) through ``cmap`` and ``norm``."""
    if frame.n == 0:
        return None
    xz = geometry.project(frame.pos) * 1e3
    d = 2e3 * species.radii(frame)
    order = np.argsort(-geometry.axial(frame.pos), kind="stable")
    if values is None:
        # one RGBA row per particle from the two species colours (not one colour name each,
        # which matplotlib would convert particle by particle)
        large = species.is_large(frame)
        style = {
            "facecolors": to_rgba_array([SMALL_COLOUR, LARGE_COLOUR])[large[order].astype(np.intp)]
        }
    else:
        style = {"array": values[order], "cmap": cmap, "norm": norm}
    ec = EllipseCollection(
        d[order],
        d[order],
        np.zeros(frame.n),
        units="xy",
        offsets=xz[order],
        offset_transform=ax.transData,
        edgecolors="none",
        alpha=alpha,
        zorder=2,
        **style,
    )
    ax.add_collection(ec)
    return ec


def particle_figure(
    frame: ParticleFrame,
    species: SpeciesSpec,
    geometry: DrumGeometry,
    title: str = "",
    path: Optional[Path] = None,
    dpi: int = 150,
):
    fig = Figure(figsize=(6.4, 6.4))
    ax = fig.subplots()
    draw_particles(ax, frame, species, geometry)
    draw_drum(ax, geometry)
    ax.legend(
        handles=[
            Patch(color=LARGE_COLOUR, label="large"),
            Patch(color=SMALL_COLOUR, label="small"),
        ],
        loc="upper right",
        frameon=True,
    )
    ax.set_title(title)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig


def snapshot_grid_figure(
    rows: Sequence[Sequence[tuple]],
    species: SpeciesSpec,
    geometries: Sequence[DrumGeometry],
    path: Optional[Path] = None,
    dpi: int = 130,
):
    """Paper-style panel figure (Figs. 4, 5): one row per run, one column per time.

    ``rows[i]``: list of (frame, title) for run i, drawn in the drum of ``geometries[i]``."""
    nr = len(rows)
    nc = max(len(r) for r in rows)
    lines = max((t.count("\n") + 1 for r in rows for _, t in r), default=1)
    fig = Figure(figsize=(3.2 * nc, 3.1 * nr + 0.16 * lines * nr))
    axes = fig.subplots(nr, nc, squeeze=False)
    for i, row in enumerate(rows):
        for j in range(nc):
            ax = axes[i][j]
            if j >= len(row):
                ax.axis("off")
                continue
            frame, title = row[j]
            draw_particles(ax, frame, species, geometries[i])
            draw_drum(ax, geometries[i])
            ax.set_title(title, fontsize=8.5)
            ax.tick_params(labelsize=7)
            if i < nr - 1:
                ax.set_xlabel("")
            if j:
                ax.set_ylabel("")
    fig.legend(
        handles=[
            Patch(color=LARGE_COLOUR, label="large"),
            Patch(color=SMALL_COLOUR, label="small"),
        ],
        loc="lower center",
        ncol=2,
        frameon=False,
    )
    fig.tight_layout(rect=(0, 0.04, 1, 0.99), h_pad=4.0)
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig


def composition_figure(
    stats: CellStats,
    geometry: DrumGeometry,
    title: str = "",
    path: Optional[Path] = None,
    dpi: int = 150,
    tracked: str = "tracked species",
):
    """Map of a_i, the volume fraction of the ``tracked`` species per segregation cell, clipped
    to the drum (cells cut by the wall are drawn up to the wall)."""
    fig = Figure(figsize=(6.8, 6.0))
    ax = fig.subplots()
    c = stats.cell * 1e3
    ox, oz = np.asarray(stats.origin) * 1e3
    ix0, iz0 = stats.ix.min(), stats.iz.min()
    grid = np.full((stats.iz.max() - iz0 + 1, stats.ix.max() - ix0 + 1), np.nan)
    grid[stats.iz - iz0, stats.ix - ix0] = stats.a
    extent = (
        ox + ix0 * c,
        ox + (stats.ix.max() + 1) * c,
        oz + iz0 * c,
        oz + (stats.iz.max() + 1) * c,
    )
    im = ax.imshow(
        grid,
        origin="lower",
        extent=extent,
        cmap="cividis_r",
        vmin=0,
        vmax=1,
        interpolation="nearest",
        zorder=1,
    )
    draw_drum(ax, geometry)
    im.set_clip_path(Circle((0, 0), geometry.radius * 1e3, transform=ax.transData))
    cb = fig.colorbar(im, ax=ax, shrink=0.85)
    cb.set_label(f"a_i: volume fraction of the {tracked} per cell")
    ax.set_title(title or f"local composition, S = {stats.index():.3f}")
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig


def _draw_plateau(ax, pl: Dict, col: str) -> None:
    """Plateau of one curve: the mean over its window (line), the fluctuation band (shaded, for
    a single run: +/- one standard deviation of the frames) and the confidence interval of the
    mean (error bar just after the window's end)."""
    x0, x1 = pl["start"], pl["end"]
    ax.hlines(pl["mean"], x0, x1, color=col, lw=1.0, alpha=0.9)
    if pl.get("fluctuation") is not None:
        f = pl["fluctuation"]
        ax.fill_between([x0, x1], pl["mean"] - f, pl["mean"] + f, color=col, alpha=0.12, lw=0)
    xe = x1 + 0.015 * (ax.get_xlim()[1] - ax.get_xlim()[0])
    err = [[pl["mean"] - pl["low"]], [pl["high"] - pl["mean"]]]
    ax.errorbar([xe], [pl["mean"]], yerr=err, fmt="D", ms=4, color=col, capsize=4, lw=1.6)


def _draw_curve(ax, cur: Dict, col: str, st) -> None:
    for m in cur.get("members", []):
        ax.plot(cur["x"], m, "-", lw=0.6, color=col, alpha=0.35)
    if cur.get("spread") is not None:
        S, sp = np.asarray(cur["S"], float), np.asarray(cur["spread"], float)
        ax.fill_between(cur["x"], S - sp, S + sp, color=col, alpha=0.15, lw=0)
    ax.plot(cur["x"], cur["S"], "-o", ms=3, lw=1.8, color=col, label=cur["label"])
    if st is not None:
        ax.axvline(st.x_fast_end, color=col, ls="--", lw=0.9, alpha=0.8)
        ax.axvline(st.x_steady_start, color=col, ls=":", lw=1.2, alpha=0.8)
        if cur.get("plateau") is None:
            ax.axhspan(st.S_steady - st.band, st.S_steady + st.band, color=col, alpha=0.08)
    if cur.get("plateau") is not None:
        _draw_plateau(ax, cur["plateau"], col)
    if cur.get("floor") is not None:
        _draw_floor(ax, cur["floor"], col)


def _draw_floor(ax, floor, col: str) -> None:
    """S of a random mix (mean, standard deviation): the level a perfectly mixed bed shows with
    these cells, as a dash-dot line with its band."""
    mean, sd = floor
    ax.axhline(mean, color=col, ls="-.", lw=1.0, alpha=0.8)
    ax.axhspan(mean - sd, mean + sd, color=col, alpha=0.06, lw=0)


def segregation_figure(
    curves: Sequence[Dict],
    path: Optional[Path] = None,
    xlabel: str = "revolutions",
    reference: Optional[Dict] = None,
    stages: Optional[Sequence] = None,
    dpi: int = 150,
):
    """S against revolutions (or time) for one or several runs, optional reference and stages.

    ``curves``: dicts with keys label, x, S; optional ``members`` (member S arrays on the same
    x, drawn thin), ``spread`` (per-frame standard deviation across members, shaded
    S +/- spread) and ``plateau`` (dict mean, low, high, start, end, optional fluctuation: the
    plateau line, its band and the confidence interval of the mean as an error bar).
    ``stages``: matching list of Stages or None; a curve without a plateau gets the stage band
    (plateau +/- tolerance) shaded instead. ``floor``: (mean, sd) of S of a random mix, drawn
    as a dash-dot line.
    """
    fig = Figure(figsize=(7.0, 4.4))
    ax = fig.subplots()
    xs = [np.asarray(c["x"], float) for c in curves if len(c["x"])]
    if xs:
        lo, hi = min(float(np.nanmin(x)) for x in xs), max(float(np.nanmax(x)) for x in xs)
        span = hi - lo if hi > lo else 1.0
        ax.set_xlim(lo - 0.02 * span, hi + 0.06 * span)
    for k, cur in enumerate(curves):
        st = stages[k] if stages is not None and k < len(stages) else None
        _draw_curve(ax, cur, run_colour(cur["label"], k), st)
    if reference is not None:
        ax.plot(
            reference["x"],
            reference["S"],
            "s",
            mfc="none",
            color="k",
            ms=5,
            label=reference.get("label", "reference"),
        )
    ax.set_xlabel(xlabel)
    ax.set_ylabel("segregation index S")
    ax.set_ylim(
        0, max(0.55, max((np.nanmax(c["S"]) for c in curves if len(c["S"])), default=0.5) * 1.08)
    )
    ax.grid(alpha=0.3)
    if stages is not None and any(s is not None for s in stages):
        ax.plot([], [], "k--", lw=0.9, label="end of fast mixing")
        ax.plot([], [], "k:", lw=1.2, label="start of steady state")
    if any(c.get("floor") is not None for c in curves):
        ax.plot([], [], "k-.", lw=1.0, label="S of a random mix")
    if any(c.get("plateau") is not None for c in curves):
        ax.errorbar([], [], yerr=[], fmt="D", ms=4, color="k", capsize=4, label="plateau, 95 % CI")
    ax.legend(frameon=False)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig


def draw_chains(
    ax,
    chains: Chains,
    cmap: str = "inferno_r",
    vmax_rel: float = 3.0,
    max_width: float = 2.6,
    label: str = "f / <f>",
    fig=None,
    extent_mm: Optional[float] = None,
):
    """Segments between centres (mm); colour by f/<f>, width proportional to f up to the 99th
    percentile force (the paper: "thickness and brightness proportional to the force").

    With ``extent_mm`` (the plotted width in mm) the widths are capped at half the typical
    segment length on paper, so that a paper-scale network (segments of 3 mm in a 500 mm drum)
    stays a network instead of a blot. Strong segments are drawn last."""
    if chains.n == 0:
        ax.text(0.5, 0.5, "no pairs", transform=ax.transAxes, ha="center")
        return None
    mean = float(np.mean(chains.force))
    rel = chains.force / mean if mean > 0 else np.zeros(chains.n)
    order = np.argsort(rel)
    segs = np.stack([chains.p1[order], chains.p2[order]], axis=1) * 1e3
    min_width = 0.1
    if extent_mm:
        axes_pt = ax.get_position().width * ax.figure.get_figwidth() * 72.0
        seg_pt = (
            float(np.median(np.linalg.norm(segs[:, 1] - segs[:, 0], axis=1))) / extent_mm * axes_pt
        )
        max_width = min(max_width, 0.5 * seg_pt)
        min_width = min(min_width, 0.05 * seg_pt)
    f99 = float(np.percentile(rel, 99)) if chains.n > 1 else float(rel.max())
    scale = f99 if f99 > 0 else 1.0
    width = min_width + max_width * np.clip(rel[order] / scale, 0, 1)
    lc = LineCollection(
        segs, linewidths=width, cmap=cmap, norm=Normalize(0, vmax_rel), capstyle="round", zorder=3
    )
    lc.set_array(rel[order])
    ax.add_collection(lc)
    if fig is not None:
        cb = fig.colorbar(lc, ax=ax, shrink=0.85, extend="max")
        cb.set_label(label)
    return lc


def force_network_figure(
    chains: Chains,
    geometry: DrumGeometry,
    title: str,
    path: Optional[Path] = None,
    dpi: int = 170,
    cmap: str = "inferno_r",
):
    fig = Figure(figsize=(7.0, 6.2))
    ax = fig.subplots()
    draw_chains(ax, chains, cmap=cmap, fig=fig, extent_mm=2.1e3 * geometry.radius)
    draw_drum(ax, geometry)
    if chains.n:
        ax.set_title(f"{title}\n{chains.n} segments, <f> = {np.mean(chains.force):.3g} N")
    else:
        ax.set_title(title)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig


def force_distribution_figure(series: Sequence[Dict], path: Optional[Path] = None, dpi: int = 150):
    """P(f/<f>) of several networks; ``series``: dicts with label and force array."""
    fig = Figure(figsize=(6.4, 4.2))
    ax = fig.subplots()
    for k, s in enumerate(series):
        edges, dens, mean = force_histogram(np.asarray(s["force"]))
        if mean <= 0:
            continue
        mid = 0.5 * (edges[1:] + edges[:-1])
        ax.semilogy(
            mid[dens > 0],
            dens[dens > 0],
            marker="o",
            ms=3,
            color=run_colour(s["label"], k),
            ls=s.get("ls", "-"),
            label=f"{s['label']} (<f> = {mean:.3g} N)",
        )
    ax.set_xlabel("f / <f>")
    ax.set_ylabel("probability density")
    ax.grid(alpha=0.3, which="both")
    ax.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig


def pattern_spectrum_figure(results: List[Dict], path: Optional[Path] = None, dpi: int = 150):
    """Angular Fourier spectrum P_m of the large fraction (pattern analysis)."""
    fig = Figure(figsize=(6.0, 3.8))
    ax = fig.subplots()
    for k, r in enumerate(results):
        P = np.asarray(r["spectrum"])
        m = np.arange(P.size)
        ax.plot(
            m[1:],
            P[1:],
            "-o",
            ms=4,
            color=run_colour(r["label"], k),
            label=f"{r['label']}: {r['pattern']}"
            + (f" ({r['n_petals']} petals)" if r["pattern"] == "petal" else ""),
        )
        ax.axhline(4 * r["noise_amplitude"], color=run_colour(r["label"], k), ls=":", lw=1)
    ax.set_xlabel("angular mode m")
    ax.set_ylabel("amplitude of large-fraction variation")
    ax.grid(alpha=0.3)
    ax.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig


def liquid_figure(
    frame: ParticleFrame,
    held_content: np.ndarray,
    rows: Sequence[Dict],
    content: float,
    species: SpeciesSpec,
    geometry: DrumGeometry,
    title: str = "",
    path: Optional[Path] = None,
    series: Optional[Sequence[Dict]] = None,
    dpi: int = 150,
):
    """Where the liquid sits (drumpost.liquid): (a) one frame's particles coloured by the liquid
    they hold over the starting content c_0; (b) per radial ring and species the held and the
    film content over c_0 (means with their 95 % intervals when ``rows`` are an ensemble's);
    (c) with ``series``, the whole bed's held content per species over revolutions."""
    ncol = 3 if series else 2
    fig = Figure(figsize=(5.5 * ncol, 4.8))
    axes = fig.subplots(1, ncol, gridspec_kw={"width_ratios": [1.0, 1.15, 1.15][:ncol]})
    ax, bx = axes[0], axes[1]
    ec = draw_particles(
        ax,
        frame,
        species,
        geometry,
        values=held_content / content,
        cmap="RdBu_r",
        norm=Normalize(0.0, 2.0),
    )
    draw_drum(ax, geometry)
    fig.colorbar(ec, ax=ax, shrink=0.8, label="liquid held / starting content $c_0$")
    ax.set_title(f"(a) step {frame.step}", fontsize=10)
    colours = (("small", "#d08c00"), ("large", LARGE_COLOUR))
    for sp, col in colours:
        mine = [r for r in rows if r["species"] == sp and r["ring"] != "all"]
        x = np.array([0.5 * (r["r_in/R"] + r["r_out/R"]) for r in mine])
        for key, style, name in (("held_content", "-o", "held"), ("film_content", "--s", "film")):
            y, lo, hi = (_column(mine, key + k) / content for k in ("", "_low", "_high"))
            err = np.vstack([y - lo, hi - y])
            bx.errorbar(x, y, yerr=np.where(np.isfinite(err), err, 0.0), fmt=style, color=col,
                        ms=5, capsize=3, mfc=col if name == "held" else "white",
                        label=f"{sp}, {name}")  # fmt: skip
    bx.axhline(1.0, color="#888888", ls=":", lw=1.2, label="static film ($c = c_0$)")
    bx.set_xlabel("radial ring centre r / R")
    bx.set_ylabel("content / $c_0$ (mean, 95 % interval)")
    bx.set_xlim(0.0, 1.0)
    bx.grid(alpha=0.3)
    bx.legend(frameon=False, fontsize=8, ncol=2)
    bx.set_title("(b) per species and radial ring", fontsize=10)
    if series:
        _liquid_series(axes[2], series, content, colours)
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=dpi)
    return fig


def _column(rows: Sequence[Dict], key: str) -> np.ndarray:
    """A column of rows as floats (NaN where missing)."""
    return np.array([np.nan if r.get(key) is None else float(r[key]) for r in rows])


def _liquid_series(ax, series: Sequence[Dict], content: float, colours) -> None:
    """(c) of liquid_figure: held content of each species over revolutions, 95 % band."""
    for sp, col in colours:
        mine = [r for r in series if r["species"] == sp]
        x = _column(mine, "revolutions")
        y, lo, hi = (_column(mine, "held_content" + k) / content for k in ("", "_low", "_high"))
        ax.plot(x, y, color=col, lw=1.6, label=f"{sp}, held")
        ax.fill_between(x, lo, hi, color=col, alpha=0.25, lw=0)
    ax.axhline(1.0, color="#888888", ls=":", lw=1.2)
    ax.set_xlabel("revolutions")
    ax.set_ylabel("whole bed: held / $c_0$")
    ax.grid(alpha=0.3)
    ax.legend(frameon=False, fontsize=8)
    ax.set_title("(c) over time", fontsize=10)
