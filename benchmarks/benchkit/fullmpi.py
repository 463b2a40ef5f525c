"""The full drum on several MPI ranks: measured 1 -> 2 rank speedup, and the work model of
benchkit/scaling.py checked against per-rank instruction counts.

Both start from the case's own settled state (benchkit/fulldrum.py) with the case's
decomposition: slabs along x (`processors * 1 1`) moved by `fix balance/slab 1000 1.05` (the
cases' default, cases/include/system.in), the pack's models, primitive walls.

  fullmpi      wall time per rotating step (LIGGGHTS' loop time, setup excluded) on 1 and 2
               ranks, dry and wet, interleaved repetitions (1, 2, 1, 2, ...), with LIGGGHTS'
               timing breakdown (Pair, Neigh, Comm, Other) of each run, the share of the wall
               time the ranks were on a CPU (CPU time / (ranks x wall); < 1 when other processes
               took the cores), and two independent 1-rank runs at once (their throughput
               against one run: how much two full-size runs slow each other on this machine)
  fullmpiwork  callgrind on 1, 2 and 4 ranks (instructions outside the MPI library = work),
               each rank's share of the work against the share the work model predicts from the
               particles each rank owns at the start of the timed run (drum_run.in -var
               rank_dump 1), and the ghost cost c_ghost that the counts give (least squares
               over the parallel overheads of the rank counts)
"""

from __future__ import annotations

import os
import re
import statistics
from pathlib import Path

import numpy as np

from . import callgrind, fulldrum, report, scaling, states
from .config import Config
from .liggghts import SCENES
from .measure import Series, Variant, as_dict, interleave, ratio
from .report import Row

SPEEDUP_GOAL = 1.85
PARTS = ("Pair", "Neigh", "Comm", "Modify", "Other")


def _base(cache: Path, rundir: Path, wet: int, nsteps: int, np_: int) -> dict[str, object]:
    return {
        "state": fulldrum.case_state(cache, rundir),
        "D": 0.5,
        "meshfile": states.drum_mesh(cache, 0.5),
        "model": "lsd",
        "wet": wet,
        "drywalls": 0,
        "walls": "primitive",
        "nsteps": nsteps,
        "steps_per_tc": fulldrum.MEASURED_STEPS_PER_TC,
        "pgrid": "1 1 1" if np_ == 1 else "* 1 1",
        "balance": 1 if np_ > 1 else 0,
    }


def speedup(cfg: Config, cache: Path, work: Path, raw: dict, rundir: Path | None) -> list[Row]:
    """1 -> 2 ranks, dry and wet: paired speedups of interleaved runs, the timing breakdown, and
    two independent 1-rank runs at once."""
    if skip := fulldrum.skipped("fullmpi", rundir):
        return skip
    variants = [
        Variant(
            f"lsd_{w}_{tag}",
            SCENES / "drum_run.in",
            _base(cache, rundir, int(w == "wet"), cfg.fullmpi_steps, n),
            n,
            copies,
        )
        for w in ("dry", "wet")
        for tag, n, copies in (("np1", 1, 1), ("np2", 2, 1), ("np1_twice", 1, 2))
    ]
    series = interleave(variants, cfg.fullmpi_reps, work / "fullmpi", desc="full drum 1/2 ranks")
    raw["fullmpi"] = as_dict(series)
    rows = [_time_row(name, s) for name, s in series.items()]
    for w in ("dry", "wet"):
        one = series[f"lsd_{w}_np1"]
        for two, label in (
            (f"lsd_{w}_np2", "speedup 1 -> 2 ranks"),
            (f"lsd_{w}_np1_twice", "throughput of two 1-rank runs at once / one"),
        ):
            r = ratio(one, series[two])
            raw[f"fullmpi/{w}/{two}"] = r
            if "error" in r:
                rows.append(report.row("fullmpi", SCENE, f"lsd {w} {label}", None, "x", r["error"]))
                continue
            f = 1 if two.endswith("np2") else 2
            rows.append(
                report.row(
                    "fullmpi",
                    SCENE,
                    f"lsd {w} {label}",
                    f * r["paired_median"],
                    "x",
                    (
                        f"target >= {SPEEDUP_GOAL}; "
                        if f == 1
                        else "two full-size runs share the caches and memory bandwidth "
                        "of the two cores; "
                    )
                    + f"median of {r['reps']} interleaved pairs "
                    f"(min {f * r['paired_min']:.3f}, max "
                    f"{f * r['paired_max']:.3f}), min/min {f * r['min_over_min']:.3f}; load avg "
                    f"{os.getloadavg()[0]:.1f}",
                )
            )
    return rows


SCENE = "full drum (case state), primitive walls"


def _time_row(name: str, s: Series) -> Row:
    if not s.ok:
        return report.row(
            "fullmpi", SCENE, f"{name} time per step", None, "s/step", f"failed: {s.error}"
        )
    parts = {k: statistics.median(p.get(k, 0.0) for p in s.parts) / s.steps for k in PARTS}
    busy = statistics.median(c / (s.np * w) for c, w in zip(s.cpu, s.wall))
    return report.row(
        "fullmpi",
        SCENE,
        f"{name} time per step",
        min(s.loop) / s.steps,
        "s/step",
        f"min of {len(s.loop)}, median {statistics.median(s.loop) / s.steps:.4g}; "
        f"{s.steps} steps, {s.neigh_builds} neighbour builds, "
        f"atoms max/ave {s.imbalance:.3f}; per step (median) "
        + ", ".join(f"{k} {1e3 * v:.3g} ms" for k, v in parts.items() if v)
        + ("" if name.endswith("twice") else f"; CPU / (ranks x wall) {busy:.2f}"),
    )


def rank_work(cfg: Config, cache: Path, work: Path, raw: dict, rundir: Path | None) -> list[Row]:
    """Per-rank work (callgrind) on 1, 2, 4 ranks against the work model's prediction, with
    c_ghost fitted to the measured parallel overheads."""
    if skip := fulldrum.skipped("fullmpiwork", rundir):
        return skip
    if not callgrind.available():
        return [report.row("fullmpiwork", "-", "instructions", None, "", "valgrind not installed")]
    script = SCENES / "drum_run.in"
    one = callgrind.count_ranks(
        script, _base(cache, rundir, 0, cfg.full_cg_steps, 1), work / "fullmpiwork" / "np1", 1
    )
    raw["fullmpiwork/np1"] = one
    w1 = float(one["work_sum"])
    data, _ = scaling.read_atoms(fulldrum.case_state(cache, rundir))
    x, r = data[:, 4:7], 0.5 * data[:, 2]
    cost = scaling.particle_cost(x, r)
    counts, models = {}, {}
    for n in cfg.fullmpi_cg_ranks:
        wd = work / "fullmpiwork" / f"np{n}"
        counts[n] = callgrind.count_ranks(
            script,
            {**_base(cache, rundir, 0, cfg.full_cg_steps, n), "rank_dump": 1, "rank_dump_dir": wd},
            wd,
            n,
        )
        owner = scaling.read_owners(wd, data[:, 0])
        lo, hi = scaling.owned_slabs(x, owner)
        models[n] = scaling.rank_work(
            x, cost, np.ones(len(x)), owner, lo, hi, scaling.ghost_reach(r), [0], 0.0
        )
        counts[n]["nghost_liggghts"] = _nghost(wd / "log.liggghts")
        raw[f"fullmpiwork/np{n}"] = {
            **counts[n],
            "model": {k: getattr(models[n], k).tolist() for k in ("cost", "local", "ghosts")},
        }
    c_fit, per_n = fitted_c_ghost(w1, counts, models)
    raw["fullmpiwork/c_ghost_fit"] = {"all": c_fit, **{f"np{n}": c for n, c in per_n.items()}}
    rows = [
        report.row(
            "fullmpiwork",
            "full drum, work model",
            "c_ghost",
            c_fit,
            "",
            "least squares over the parallel overheads of "
            + ", ".join(f"{n} ranks ({c:.3g} alone)" for n, c in per_n.items())
            + f"; the scaling group uses {scaling.C_GHOST}",
        )
    ]
    for n in cfg.fullmpi_cg_ranks:
        rows += _compare_rows(n, counts[n], models[n], w1, c_fit)
    return rows


def fitted_c_ghost(w1: float, counts: dict, models: dict) -> tuple[float, dict[int, float]]:
    """c_ghost for which the modelled work sum_k cost_k (1 + c ghosts_k / local_k), in units of
    the 1-rank work per cost, matches the measured sum of the per-rank work: least squares over
    the rank counts, and the value of each rank count alone."""
    extra, unit = {}, {}
    for n, m in models.items():
        scale = w1 / m.total_cost
        unit[n] = scale * float(np.sum(m.cost * m.ghosts / m.local))
        extra[n] = counts[n]["work_sum"] - scale * float(m.cost.sum())
    c = sum(extra[n] * unit[n] for n in models) / sum(unit[n] ** 2 for n in models)
    return c, {n: extra[n] / unit[n] for n in models}


def _nghost(log: Path) -> str:
    """Ghosts per rank that LIGGGHTS reports for the timed run (the last run of the log)."""
    m = re.findall(r"^Nghost:\s+\S+ ave (\S+) max (\S+) min", log.read_text(errors="replace"), re.M)
    return f"{float(m[-1][0]):.0f} max, {float(m[-1][1]):.0f} min" if m else "n/a"


def _compare_rows(n: int, c: dict, m: scaling.RankWork, w1: float, cg: float) -> list[Row]:
    rows: list[Row] = []
    scene = f"full drum, {n} ranks"
    work = np.array([rk["work"] for rk in c["ranks"]])
    pred = m.cost * (1.0 + cg * m.ghosts / m.local) * (w1 / m.total_cost)
    for k in range(n):
        rows.append(
            report.row(
                "fullmpiwork",
                scene,
                f"rank {k}: work model / measured",
                pred[k] / work[k],
                "x",
                f"measured {work[k]:.4e} Ir (share {work[k] / work.sum():.4f}), model share "
                f"{pred[k] / pred.sum():.4f}; {m.local[k]:.0f} beads, {m.ghosts[k]:.0f} ghosts",
            )
        )
    for label, mod, mea in (
        ("imbalance max/mean", pred.max() / pred.mean(), work.max() / work.mean()),
        ("efficiency E", w1 / (n * pred.max()), w1 / (n * work.max())),
        ("parallel overhead (sum / 1 rank)", pred.sum() / w1, work.sum() / w1),
    ):
        rows.append(
            report.row(
                "fullmpiwork",
                scene,
                f"{label}, measured",
                mea,
                "x",
                f"callgrind, {c['steps']} steps; 1 rank {w1:.4e} Ir",
            )
        )
        rows.append(
            report.row(
                "fullmpiwork",
                scene,
                f"{label}, work model",
                mod,
                "x",
                f"c_ghost {cg:.3g}; ghosts model {m.ghosts.max():.0f} max, "
                f"{m.ghosts.min():.0f} min, LIGGGHTS {c['nghost_liggghts']}",
            )
        )
    return rows
