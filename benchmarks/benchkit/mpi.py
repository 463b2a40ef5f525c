"""Groups `mpi` and `mpiwork`: 1 -> 2 MPI ranks on the demo drum and the bed, wall time and the
per-rank instructions outside the MPI library."""

from __future__ import annotations

import os
from pathlib import Path

from . import callgrind, report, scaling
from .config import Config
from .measure import Variant, as_dict, interleave, ratio
from .models import scenes
from .report import Row


def _shifted_state(base: dict, cache: Path) -> tuple[Path, float]:
    """Static balance: a copy of the scene's state whose box is re-centred on the work median, so
    that the equal 2-slab grid cuts there. Returns the copy and the cut position [m]."""
    shifted = cache / f"{Path(str(base['state'])).stem}_shifted.data"
    return shifted, scaling.shifted_box_state(Path(str(base["state"])), shifted)


def group_mpi(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    rows: list[Row] = []
    sc = scenes(cfg, cache, "both")
    for scene, (script, base) in sc.items():
        nsteps = cfg.mpi_steps_demo if scene == "demo" else cfg.mpi_steps_bed
        grid, alt = ("* 1 1", "1 1 *") if scene == "demo" else ("2 1 1", "1 2 1")
        b = {**base, "model": "lsd", "wet": 0, "nsteps": nsteps, "pgrid": grid}
        variants = [
            Variant("np1", script, {**b, "pgrid": "1 1 1"}, 1),
            Variant("np2", script, b, 2),
            Variant("np2_alt", script, {**b, "pgrid": alt}, 2),
        ]
        grids = {"np1": "1 1 1", "np2": grid, "np2_alt": alt}
        if scene == "demo":
            shifted, xm = _shifted_state(base, cache)
            variants.append(Variant("np2_shifted_box", script, {**b, "state": shifted}, 2))
            grids["np2_shifted_box"] = f"{grid}, cut at x = {xm * 1000:.1f} mm"
            variants.append(Variant("np2_balanced", script, {**b, "balance": 1}, 2))
            grids["np2_balanced"] = f"{grid}, fix balance/slab 1000 1.05"
        series = interleave(variants, cfg.mpi_reps, work / "mpi" / scene, desc=f"mpi {scene}")
        raw[f"mpi/{scene}"] = as_dict(series)
        for name, s in series.items():
            if s.ok:
                sm = s.summary()
                parts = sm["parts_median"]
                g = grids[name]
                rows.append(
                    report.row(
                        "mpi",
                        scene,
                        f"{name} loop time (min)",
                        sm["loop_min"],
                        "s",
                        f"grid '{g}', atoms max/ave {s.imbalance:.2f}, "
                        f"median {sm['loop_median']:.4g} s; comm "
                        f"{parts.get('Comm', 0):.3g} s, pair {parts.get('Pair', 0):.3g} s",
                    )
                )
            else:
                rows.append(
                    report.row("mpi", scene, f"{name} loop time", None, "s", f"failed: {s.error}")
                )
        for two in [v.name for v in variants[1:]]:
            r = ratio(series["np1"], series[two])
            if "error" not in r:
                rows.append(
                    report.row(
                        "mpi",
                        scene,
                        f"speedup 1 -> 2 ranks ({two})",
                        r["paired_median"],
                        "x",
                        f"target >= 1.7 (demo); paired min {r['paired_min']:.3f}, "
                        f"max {r['paired_max']:.3f}, min/min {r['min_over_min']:.3f}; "
                        f"load avg {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores",
                    )
                )
            raw[f"mpi/{scene}/np1:{two}"] = r
    return rows


def group_mpiwork(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    if not callgrind.available():
        return [report.row("mpiwork", "-", "instructions", None, "", "valgrind not installed")]
    rows: list[Row] = []
    steps = {"bed": cfg.cg_bed_steps, "demo": cfg.cg_demo_steps}
    for scene, (script, base) in scenes(cfg, cache, "both").items():
        grid = "* 1 1" if scene == "demo" else "2 1 1"
        b = {**base, "model": "lsd", "wet": 0, "nsteps": steps[scene]}
        one = callgrind.count(script, {**b, "pgrid": "1 1 1"}, work / "mpiwork" / scene / "np1")
        two = callgrind.count_ranks(
            script, {**b, "pgrid": grid}, work / "mpiwork" / scene / "np2", 2
        )
        w1 = one["instructions"]
        runs = {"np2": two}
        if scene == "demo":
            shifted, xm = _shifted_state(base, cache)
            runs["np2_shifted_box"] = callgrind.count_ranks(
                script, {**b, "pgrid": grid, "state": shifted}, work / "mpiwork" / scene / "np2s", 2
            )
            runs["np2_shifted_box"]["cut_x"] = xm
            runs["np2_balanced"] = callgrind.count_ranks(
                script, {**b, "pgrid": grid, "balance": 1}, work / "mpiwork" / scene / "np2b", 2
            )
        raw[f"mpiwork/{scene}"] = {"np1": one, **runs}
        for name, two in runs.items():
            ranks = ", ".join(
                f"rank {k}: work {r['work']:.3e}, MPI {r['mpi']:.3e}"
                for k, r in enumerate(two["ranks"])
            )
            where = (
                f"cut at x = {two['cut_x'] * 1000:.1f} mm"
                if "cut_x" in two
                else "fix balance/slab"
                if name == "np2_balanced"
                else "cut at the box centre"
            )
            rows.append(
                report.row(
                    "mpiwork",
                    scene,
                    f"ideal speedup 1 -> 2 ranks ({name})",
                    w1 / two["work_max"],
                    "x",
                    f"grid '{grid}', {where}, {two['steps']} steps; 1 rank {w1:.3e} Ir; {ranks}",
                )
            )
            rows.append(
                report.row(
                    "mpiwork",
                    scene,
                    f"parallel overhead ({name}: work 2 ranks / 1 rank)",
                    two["work_sum"] / w1,
                    "x",
                    "ghost copies, comm packing, duplicated work",
                )
            )
            rows.append(
                report.row(
                    "mpiwork",
                    scene,
                    f"work imbalance ({name}: max / mean)",
                    two["work_max"] / (0.5 * two["work_sum"]),
                    "x",
                    where,
                )
            )
    return rows
