"""Liquid budget of the pack's liquid migration against stock easo's ``liquidtransfer``.

Both models tumble the same wet bed (the drum case's ``test`` preset, 40 mm drum, 557 beads,
mesh walls) for a fixed number of revolutions with the per-atom liquid in the particle dumps
(``-var dump_liquid 1``). For each model the total liquid over time is

    total = sum of the films + sum of the pair bridges

- pack (``cohesion liquid_bridge``, ``liquid_migration on``): the case's
  ``drum: liquid budget step ... films ... bridges ... total ...`` lines (films + every pair
  bridge once + wall bridges, the model's own ledger); the end films are ``f_liquidFilm``.
- stock (``cohesion easo/capillary/viscous``): the film of particle i is
  ``surfaceLiquidContent`` x its volume (easo uses the content as a fraction: its bridge volume is
  V_i + V_j with V_i = c_i (4/3 pi r_i^3) phi_ij, phi_ij = 1/2 (1 - sqrt(1 - r_j^2/(r_i + r_j)^2))).
  easo keeps no bridge volume in its history: the bridges counted are the pairs of the pair dump
  (``compute pair/gran/local`` lists a pair while it touches or its bridge is active), their
  volume recomputed from the dumped contents as easo computes it. easo's wall bridges are not
  dumped; they take and give nothing (a wall rupture moves no liquid), so they leave the films
  unchanged and would only add to the excess.

The initial total of both is the liquid put in at insertion, c sum(4/3 pi r^3).

Outputs: ``benchmarks/results/liquid_anchor/{totals.csv, films_end.csv, summary.json}`` and
``docs/figures/liquid_anchor.png``; one verdict line on stdout.

    python benchmarks/liquid_anchor.py --run            # runs both (about 2 x 50 s), then analyses
    python benchmarks/liquid_anchor.py                  # analyses runs/liquid_anchor_{stock,pack}
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from drumpost.dumpio import TextFrame, iter_text_frames

REPO = Path(__file__).resolve().parent.parent
RESULTS = REPO / "benchmarks" / "results" / "liquid_anchor"
FIGURE = REPO / "docs" / "figures" / "liquid_anchor.png"
LIQUID_CONTENT = 0.03  # the case's liquid_content (drum_common.in)
REVOLUTIONS = 0.5
OUT_EVERY_REV = 0.01
STOCK_CONTENT = "f_surfaceLiquidContent"
PACK_FILM = "f_liquidFilm"
PACK_IN_BRIDGES = "f_liquidInBridges"
PAIR_ID1, PAIR_ID2 = "c_pgl[7]", "c_pgl[8]"  # compute pair/gran/local "pos id ...": ids 7 and 8
STOCK_FILMS = re.compile(r"^drum: stock films step (\d+) atoms \d+ films (\S+)")
BUDGET = re.compile(
    r"^drum: liquid budget step (\d+) atoms \d+ films (\S+) bridges (\S+) total (\S+)"
)


def sphere_volume(r: np.ndarray) -> np.ndarray:
    """4/3 pi r^3."""
    return 4.0 / 3.0 * math.pi * np.asarray(r, dtype=float) ** 3


def cap_fraction(ri: np.ndarray, rj: np.ndarray) -> np.ndarray:
    """Shi & McCarthy fraction of particle i's film that sees j (as easo computes it)."""
    return 0.5 * (1.0 - np.sqrt(1.0 - rj * rj / ((ri + rj) * (ri + rj))))


def easo_bridge_volumes(
    content: np.ndarray, radius: np.ndarray, i: np.ndarray, j: np.ndarray
) -> np.ndarray:
    """easo's bridge volume of each pair (row indices i, j into content and radius)."""
    ri, rj = radius[i], radius[j]
    vi = content[i] * sphere_volume(ri) * cap_fraction(ri, rj)
    vj = content[j] * sphere_volume(rj) * cap_fraction(rj, ri)
    return vi + vj


@dataclass(frozen=True)
class Sample:
    step: int
    films: float
    bridges: float

    @property
    def total(self) -> float:
        return self.films + self.bridges


def _steps_of(folder: Path, prefix: str) -> List[int]:
    steps = []
    for p in folder.glob(f"{prefix}_*.dump"):
        m = re.fullmatch(rf"{prefix}_(\d+)\.dump", p.name)
        if m:
            steps.append(int(m.group(1)))
    return sorted(steps)


def read_frame(path: Path) -> TextFrame:
    """The single frame of one dump file."""
    frames = list(iter_text_frames(path))
    if len(frames) != 1:
        raise ValueError(f"{path}: expected one frame, found {len(frames)}")
    return frames[0]


def unique_pairs(id1: np.ndarray, id2: np.ndarray) -> np.ndarray:
    """Rows (min id, max id) of the distinct particle pairs."""
    a = np.minimum(id1, id2).astype(np.int64)
    b = np.maximum(id1, id2).astype(np.int64)
    return np.unique(np.stack([a, b], axis=1), axis=0).reshape(-1, 2)


def stock_sample(particles: TextFrame, pairs: Optional[TextFrame]) -> Sample:
    """Films and bridges of one easo output (content x volume; bridges of the listed pairs)."""
    ids = particles.column("id").astype(np.int64)
    radius = particles.column("radius")
    content = particles.column(STOCK_CONTENT)
    films = float(np.sum(content * sphere_volume(radius)))
    if pairs is None or pairs.n == 0:
        return Sample(particles.step, films, 0.0)
    row = {int(t): k for k, t in enumerate(ids)}
    pp = unique_pairs(pairs.column(PAIR_ID1), pairs.column(PAIR_ID2))
    i = np.array([row[int(a)] for a in pp[:, 0]], dtype=np.int64)
    j = np.array([row[int(b)] for b in pp[:, 1]], dtype=np.int64)
    return Sample(particles.step, films, float(np.sum(easo_bridge_volumes(content, radius, i, j))))


def stock_series(folder: Path) -> List[Sample]:
    """One sample per output step of an easo run folder."""
    out = []
    for step in _steps_of(folder, "particles"):
        pair_path = folder / f"pairs_{step}.dump"
        pairs = read_frame(pair_path) if pair_path.exists() else None
        out.append(stock_sample(read_frame(folder / f"particles_{step}.dump"), pairs))
    return out


def budget_samples(lines: Iterable[str]) -> List[Sample]:
    """The rotation's budget lines (those after the last restart of the step counter)."""
    out: List[Sample] = []
    for line in lines:
        m = BUDGET.match(line.strip())
        if not m:
            continue
        s = Sample(int(m.group(1)), float(m.group(2)), float(m.group(3)))
        if out and s.step <= out[-1].step:
            out = []  # the rotation restarts the step counter at 0
        out.append(s)
    return out


def stock_film_sums(lines: Iterable[str]) -> List[Tuple[int, float]]:
    """The rotation's ``drum: stock films`` lines (full precision; -var dump_liquid 1)."""
    out: List[Tuple[int, float]] = []
    for line in lines:
        m = STOCK_FILMS.match(line.strip())
        if not m:
            continue
        if out and int(m.group(1)) <= out[-1][0]:
            out = []
        out.append((int(m.group(1)), float(m.group(2))))
    return out


def pack_series(folder: Path) -> List[Sample]:
    """Budget lines of a pack run folder (log.liggghts)."""
    return budget_samples((folder / "log.liggghts").read_text().splitlines())


def initial_liquid(particles: TextFrame, content: float) -> float:
    """The liquid put in at insertion: c sum(4/3 pi r^3)."""
    return float(content * np.sum(sphere_volume(particles.column("radius"))))


def end_films(folder: Path, model: str, content: float) -> Dict[str, np.ndarray]:
    """Film / initial film of every particle at the last output, with id and type."""
    frame = read_frame(folder / f"particles_{_steps_of(folder, 'particles')[-1]}.dump")
    vp = sphere_volume(frame.column("radius"))
    if model == "stock":
        film = frame.column(STOCK_CONTENT) * vp
        held = film
    else:
        film = frame.column(PACK_FILM)
        held = film + frame.column(PACK_IN_BRIDGES)
    return {
        "id": frame.column("id").astype(np.int64),
        "type": frame.column("type").astype(np.int64),
        "film": film / (content * vp),
        "held": held / (content * vp),
    }


def time_step(folder: Path) -> float:
    """dt [s] from the run folder's run.params (``dt = ...``) or the log (``timestep``)."""
    params = folder / "run.params"
    if params.exists():
        for line in params.read_text().splitlines():
            m = re.match(r"^\s*dt\s*[=:]?\s*(\S+)\s*$", line)
            if m:
                return float(m.group(1))
    for line in reversed((folder / "log.liggghts").read_text().splitlines()):
        m = re.match(r"^\s*timestep\s+(\S+)", line)
        if m:
            return float(m.group(1))
    raise ValueError(f"{folder}: no time step found")


def relative(series: Sequence[Sample], initial: float) -> Dict[str, float]:
    """Extremes and end of total / initial - 1 and films / initial - 1."""
    tot = np.array([s.total for s in series]) / initial - 1.0
    fil = np.array([s.films for s in series]) / initial - 1.0
    return {
        "total_end": float(tot[-1]),
        "total_max": float(tot.max()),
        "total_min": float(tot.min()),
        "films_end": float(fil[-1]),
        "films_max": float(fil.max()),
        "films_min": float(fil.min()),
        "bridges_end": float(series[-1].bridges / initial),
    }


def write_totals(path: Path, rows: List[Tuple[str, float, Sample, float]]) -> None:
    """totals.csv: model, step, time, films, bridges, total, total / initial."""
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["model", "step", "time_s", "films_m3", "bridges_m3", "total_m3", "total_rel"])
        for model, dt, s, v0 in rows:
            w.writerow(
                [model, s.step, f"{s.step * dt:.6g}", f"{s.films:.17g}", f"{s.bridges:.17g}"]
                + [f"{s.total:.17g}", f"{s.total / v0:.17g}"]
            )


def write_films(path: Path, films: Dict[str, Dict[str, np.ndarray]]) -> None:
    """films_end.csv: model, id, type, film / initial film, (film + its bridges) / initial."""
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["model", "id", "type", "film_rel", "held_rel"])
        for model, f in films.items():
            for k in range(len(f["id"])):
                w.writerow(
                    [model, f["id"][k], f["type"][k], f"{f['film'][k]:.10g}"]
                    + [f"{f['held'][k]:.10g}"]
                )


def film_stats(f: Dict[str, np.ndarray], key: str = "film") -> Dict[str, Dict[str, float]]:
    """Mean, standard deviation, min and max of f[key] (film or held) / initial per type."""
    out = {}
    for t in sorted(set(f["type"].tolist())):
        x = f[key][f["type"] == t]
        out[f"type{t}"] = {
            "n": int(x.size),
            "mean": float(x.mean()),
            "std": float(x.std()),
            "min": float(x.min()),
            "max": float(x.max()),
        }
    return out


def plot(
    series: Dict[str, Tuple[np.ndarray, np.ndarray]],
    films: Dict[str, Dict[str, np.ndarray]],
    path: Path,
) -> None:
    """Total / initial vs time; histograms of the end films / initial per model and type."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for model, (t, rel) in series.items():
        a.plot(t, rel, label=model, marker="." if model == "stock" else None)
    a.axhline(1.0, color="k", lw=0.5)
    a.set_xlabel("time [s]")
    a.set_ylabel("total liquid / initial")
    a.legend()
    bins = np.linspace(0.0, 2.0, 41)
    for model, f in films.items():
        for t in sorted(set(f["type"].tolist())):
            label = f"{model}, type {t} ({'small' if t == 1 else 'large'})"
            b.hist(
                np.clip(f["film"][f["type"] == t], 0, 2), bins=bins, histtype="step", label=label
            )
    b.set_xlabel("film at the end / initial film")
    b.set_ylabel("particles")
    b.legend(fontsize=8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def run_case(model: str, rundir: Path, revolutions: float, binary: str) -> None:
    """One drum run (preset test, mesh walls, liquid in the dumps) into rundir."""
    extra = ["-var", "model", "stock"] if model == "stock" else ["-var", "liquid_migration", "1"]
    cmd = [binary, "-in", "cases/drum_wet.in", "-var", "preset", "test", "-var", "walls", "mesh"]
    cmd += extra + ["-var", "dump_liquid", "1", "-var", "revolutions", str(revolutions)]
    cmd += ["-var", "out_every_rev", str(OUT_EVERY_REV), "-var", "checkpoint_every_rev"]
    cmd += [str(revolutions), "-var", "rundir", str(rundir), "-var", "dump_ext", "dump"]
    cmd += ["-var", "overwrite", "1", "-log", "none"]
    subprocess.run(cmd, cwd=REPO, check=True, stdout=subprocess.DEVNULL)


def _film_print_drift(folder: Path, v0: float) -> Optional[float]:
    """max |films / initial - 1| over the stock films lines of the log (None without them)."""
    log = folder / "log.liggghts"
    sums = stock_film_sums(log.read_text().splitlines()) if log.exists() else []
    return max(abs(f / v0 - 1.0) for _, f in sums) if sums else None


def analyse(
    stock_dir: Path,
    pack_dir: Path,
    content: float,
    out_dir: Path = RESULTS,
    figure: Optional[Path] = FIGURE,
) -> Dict[str, object]:
    """Write the results (and the figure unless None); return the summary."""
    first = read_frame(stock_dir / f"particles_{_steps_of(stock_dir, 'particles')[0]}.dump")
    v0 = initial_liquid(first, content)
    stock, pack = stock_series(stock_dir), pack_series(pack_dir)
    v0_pack = initial_liquid(
        read_frame(pack_dir / f"particles_{_steps_of(pack_dir, 'particles')[0]}.dump"), content
    )
    dts = {"stock": time_step(stock_dir), "pack": time_step(pack_dir)}
    films = {m: end_films(d, m, content) for m, d in (("stock", stock_dir), ("pack", pack_dir))}
    out_dir.mkdir(parents=True, exist_ok=True)
    rows = [("stock", dts["stock"], s, v0) for s in stock]
    rows += [("pack", dts["pack"], s, v0_pack) for s in pack]
    write_totals(out_dir / "totals.csv", rows)
    write_films(out_dir / "films_end.csv", films)
    summary = {
        "initial_m3": {"stock": v0, "pack": v0_pack},
        "stock": relative(stock, v0) | {"end_films": film_stats(films["stock"])},
        "pack": relative(pack, v0_pack)
        | {"end_films": film_stats(films["pack"]), "end_held": film_stats(films["pack"], "held")},
        "stock_negative_films": int(np.sum(films["stock"]["film"] < 0)),
        "stock_films_print_max_abs_rel": _film_print_drift(stock_dir, v0),
        "pack_total_max_abs_rel": float(
            max(abs(s.total / v0_pack - 1.0) for s in pack) if pack else float("nan")
        ),
    }
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    if figure is None:
        return summary
    series = {
        m: (np.array([s.step for s in ser]) * dts[m], np.array([s.total for s in ser]) / v)
        for m, ser, v in (("stock", stock, v0), ("pack", pack, v0_pack))
    }
    plot(series, films, figure)
    return summary


def verdict(summary: Dict[str, object]) -> str:
    """One line: how much liquid each model creates or loses relative to the initial total."""
    s, p = summary["stock"], summary["pack"]
    return (
        f"stock easo: total {100 * s['total_end']:+.2f} % at the end"
        f" (max {100 * s['total_max']:+.2f} %, all in bridges taken from no film), films max |dev| "
        f"{summary['stock_films_print_max_abs_rel'] or abs(s['films_end']):.1e};"
        f" pack: total {100 * p['total_end']:+.1e} % (max |dev| "
        f"{summary['pack_total_max_abs_rel']:.1e})"
    )


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--run", action="store_true", help="run both models first (one at a time)")
    ap.add_argument("--binary", default="build/liggghts", help="LIGGGHTS binary (with --run)")
    ap.add_argument("--revolutions", type=float, default=REVOLUTIONS, help="with --run")
    ap.add_argument("--stock", type=Path, default=Path("runs/liquid_anchor_stock"))
    ap.add_argument("--pack", type=Path, default=Path("runs/liquid_anchor_pack"))
    ap.add_argument("--content", type=float, default=LIQUID_CONTENT, help="liquid_content c")
    args = ap.parse_args(argv)
    stock_dir = args.stock if args.stock.is_absolute() else REPO / args.stock
    pack_dir = args.pack if args.pack.is_absolute() else REPO / args.pack
    if args.run:
        run_case("stock", stock_dir, args.revolutions, args.binary)
        run_case("pack", pack_dir, args.revolutions, args.binary)
    print(verdict(analyse(stock_dir, pack_dir, args.content)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
