"""``drumpost forces``: contact and liquid-bridge force networks of one pair frame."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import DrumpostError
from ..outputs import check_all_writable, write_csv
from ..runfolder import natural_sorted
from . import _common as c

NAME = "forces"
HELP = "contact and liquid-bridge force chains and statistics"
DESCRIPTION = (
    "Force networks of one pair frame (default: the last): coordination number, "
    "f/<f> distribution, LL/SS/LS shares, bridges per particle; pictures of the "
    "chains."
)


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "pairs",
        nargs="+",
        metavar="PAIRDUMP",
        help="dump local files of compute pair/gran/local (or .vtu)",
    )
    p.add_argument(
        "--particles",
        nargs="+",
        metavar="DUMP",
        help="particle dumps (species, radii, ids; positions if the pairs lack pos)",
    )
    p.add_argument(
        "--bridges",
        nargs="+",
        metavar="DUMP",
        help="separate bridge-force pair dumps, if the run writes them",
    )
    p.add_argument("--step", type=int, help="pair frame to use (default last)")
    p.add_argument(
        "--measure",
        choices=("normal", "total"),
        default="normal",
        help="contact force magnitude: normal part (Gao et al. 2011, Fig. 7) or total",
    )
    p.add_argument("--contacts-plot", help="PNG of the contact-force chains")
    p.add_argument("--bridges-plot", help="PNG of the liquid-bridge-force chains")
    p.add_argument("--histogram", help="PNG of the f/<f> distributions")
    p.add_argument("--stats", help="CSV of the statistics")
    c.add_pairs(p)
    c.add_common(p)


def _pair_frame(paths, lay, log, hist, step):
    from ..pairs import iter_pair_frames

    frame = None
    for fr in iter_pair_frames(paths, lay, log.pair_computes, hist):
        if step is None or fr.step == step:
            frame = fr
            if step is not None:
                break
    if frame is None:
        raise DrumpostError("no pair frame" + (f" with step {step}" if step else ""))
    return frame


def _particles(a, step):
    from ..frames import load_particle_frames, pick_frame

    if not a.particles:
        return None
    pp = natural_sorted(a.particles)
    return load_particle_frames(pp, [step]).get(step) or pick_frame(pp, None)


def _figures(a, net, geo, step) -> None:
    from ..plots import force_distribution_figure, force_network_figure

    if a.histogram:
        force_distribution_figure(
            [
                {"label": "contacts", "force": net.contacts.force},
                {"label": "bridges", "force": net.bridges.force, "ls": "--"},
            ],
            Path(a.histogram),
        )
    if a.contacts_plot:
        force_network_figure(
            net.contacts, geo, f"contact force chains, step {step}", Path(a.contacts_plot)
        )
    if a.bridges_plot:
        force_network_figure(
            net.bridges,
            geo,
            f"liquid-bridge force chains, step {step}",
            Path(a.bridges_plot),
            cmap="viridis_r",
        )


def run(a) -> int:
    from ..forces import bridge_chains, build_networks, network_stats
    from ..pairs import history_names_for, iter_pair_frames

    paths = natural_sorted(a.pairs)
    check_all_writable([a.contacts_plot, a.bridges_plot, a.stats, a.histogram], a.force)
    run = c.files_run(paths)
    run.particles = natural_sorted(a.particles) if a.particles else []
    ctx = c.context(a, run)
    log = ctx.log
    lay = c.layout(a)
    hist = history_names_for(log.pair_models)
    frame = _pair_frame(paths, lay, log, hist, a.step)
    particles = _particles(a, frame.step)
    geo, sp = ctx.geometry, c.species(a)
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
    _figures(a, net, geo, frame.step)
    return 0
