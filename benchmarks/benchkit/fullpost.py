"""drumpost on real frames of the paper's full drum, and the disk use of a full case.

The frames come from a short rotation slice of the full drum written at a high output rate
(SLICE_COMMAND, from the settled state of `cases/drum_dry.in -var preset full`): gzip particle
dumps and two pair dumps, written by the case itself (cases/include/outputs.in). Timed:

* per particle frame: reading (the columns S needs, as `drumpost segregation` and `report` read
  them) + the segregation index S;
* per pair frame: reading + the force-network statistics of `drumpost forces`, with the particle
  frame of the same step;
* the commands themselves on the slice: `drumpost segregation`, `forces`, `report`.

A full run's frames (its particle frames and the pair frames of the default schedule, counted
from the cases' definition: full_schedule) cost the per-frame times times their number; the
per-frame times of the slice show whether that is linear. Disk: the measured mean gzip frame
sizes times the frame counts.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

from studies.casevars import case_default, case_float

from . import report
from .config import Config
from .report import Row

SLICE_COMMAND = "benchmarks/full_slice.sh runs/full_settle runs/full_slice"


def full_schedule() -> tuple[int, int]:
    """(particle frames, pair frames) of a full case at the cases' defaults, from their
    definition: outputs every out_every_rev from 0 to `revolutions`, pair frames at the
    pair_times_s times (seconds at 1 rpm) rounded to an output."""
    revs = case_float("revolutions", "full")
    every = case_float("out_every_rev", "full")
    n_out = int(round(revs / every))
    times = [float(t) for t in case_default("pair_times_s", "full").split(",")]
    pairs = {round(t / 60.0 / every) for t in times if round(t / 60.0 / every) <= n_out}
    return n_out + 1, len(pairs)


def skipped(frames: Path | None) -> list[Row]:
    """No real full-drum frames: say so (stderr, and the one 'skipped' result row returned);
    [] when there are frames to measure."""
    if frames is not None and any(frames.glob("particles_*")) and any(frames.glob("pairs_*")):
        return []
    msg = (
        f"not run: needs --frames-from FOLDER with particle and pair dumps of the full drum "
        f"({SLICE_COMMAND})"
    )
    print(f"benchmarks: group fullpost {msg}", file=sys.stderr)
    return [report.row("fullpost", "full drum frames", "drumpost", None, "", msg)]


def _timed(fn):
    c0, w0 = time.process_time(), time.perf_counter()
    out = fn()
    return time.perf_counter() - w0, time.process_time() - c0, out


def _per_frame(frames: Path) -> dict:
    """Wall and CPU seconds of each particle frame (read + S) and pair frame (read + network
    statistics), with the library calls of the drumpost commands."""
    from drumpost.forces import build_networks, network_stats
    from drumpost.frames import load_particle_frames
    from drumpost.geometry import DrumGeometry
    from drumpost.pairs import history_names_for, iter_pair_frames
    from drumpost.parallel import s_columns
    from drumpost.particles import iter_particle_frames
    from drumpost.runfolder import discover_run
    from drumpost.runmeta import resolve_radius, run_log
    from drumpost.segregation import segregation_of_frame
    from drumpost.species import SpeciesSpec

    run = discover_run(frames)
    log, params = run_log(run.log, run.root)
    radius, _ = resolve_radius(None, log, params, run.particles, DrumGeometry())
    geo, sp = DrumGeometry(radius=radius), SpeciesSpec()
    hist = history_names_for(log.pair_models)
    out: dict = {"particles": [], "pairs": [], "S": []}
    for p in run.particles:
        w, c, s = _timed(
            lambda p=p: segregation_of_frame(
                next(iter_particle_frames([p], columns=s_columns(sp))), sp, geo
            ).index()
        )
        out["particles"].append({"file": p.name, "bytes": p.stat().st_size, "wall": w, "cpu": c})
        out["S"].append(s)

    def pair(q):
        pf = next(iter_pair_frames([q], None, log.pair_computes, hist))
        fr = load_particle_frames(run.particles, [pf.step]).get(pf.step)
        return network_stats(build_networks(pf, fr, geo), fr, sp), pf.n

    for q in run.pairs:
        w, c, (_, n) = _timed(lambda q=q: pair(q))
        out["pairs"].append(
            {"file": q.name, "bytes": q.stat().st_size, "entries": n, "wall": w, "cpu": c}
        )
    return out


def _cli(args: list[str], work: Path, jobs: int) -> tuple[float, float]:
    """Wall and CPU seconds (with its worker processes) of one drumpost command."""
    cmd = [sys.executable, "-c", "import sys; from drumpost._cli import main; sys.exit(main())"]
    env = dict(os.environ, DRUMPOST_JOBS=str(jobs))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    w0 = time.perf_counter()
    subprocess.run(cmd + args, cwd=work, check=True, stdout=subprocess.DEVNULL, env=env)
    wall = time.perf_counter() - w0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _text_bytes(path: Path) -> int:
    import gzip

    with gzip.open(path, "rb") as f:
        return sum(len(b) for b in iter(lambda: f.read(1 << 24), b""))


def _linearity(ts: list[float]) -> str:
    med = statistics.median(ts)
    return (
        f"per frame {', '.join(f'{t:.3f}' for t in ts)} s; max/median {max(ts) / med:.2f}, "
        f"last/first {ts[-1] / ts[0]:.2f}"
    )


def group(cfg: Config, work: Path, raw: dict, frames: Path | None) -> list[Row]:
    """Per-frame drumpost cost on real full-drum frames, a full run's total, disk per case."""
    if skip := skipped(frames):
        return skip
    work.mkdir(parents=True, exist_ok=True)
    n_p, n_q = full_schedule()
    pf = _per_frame(frames)
    raw["fullpost/frames"] = pf
    raw["fullpost/source"] = str(frames)
    tp = [f["cpu"] for f in pf["particles"]]
    tq = [f["cpu"] for f in pf["pairs"]]
    scene = "full drum frames (slice)"
    rows: list[Row] = []
    rows.append(
        report.row(
            "fullpost",
            scene,
            "particle frame: read + S (CPU)",
            statistics.median(tp),
            "s",
            f"median of {len(tp)} frames; " + _linearity(tp),
        )
    )
    rows.append(
        report.row(
            "fullpost",
            scene,
            "pair frame: read + network stats (CPU)",
            statistics.median(tq),
            "s",
            f"median of {len(tq)} frames; {pf['pairs'][0]['entries']} entries; " + _linearity(tq),
        )
    )
    total = n_p * statistics.median(tp) + n_q * statistics.median(tq)
    rows.append(
        report.row(
            "fullpost",
            "full case (6 rev)",
            "drumpost, every frame (CPU)",
            total,
            "s",
            f"{n_p} particle frames x read + S + {n_q} pair frames x read + "
            "network stats; target <= 60 s",
        )
    )
    rows += _commands(frames, work, raw, len(tp), n_p, statistics.median(tp))
    rows += _disk(pf, frames, raw, n_p, n_q)
    return rows


def _commands(frames: Path, work: Path, raw: dict, n_slice: int, n_p: int, tp: float) -> list[Row]:
    parts = sorted(frames.glob("particles_*"))
    pairs = sorted(frames.glob("pairs_*"))
    cmds = {
        "segregation": [
            "segregation",
            str(frames),
            "--csv",
            str(work / "S.csv"),
            "--quiet",
            "--force",
            "--no-progress",
        ],
        "forces": [
            "forces",
            *map(str, pairs),
            "--particles",
            *map(str, parts),
            "--stats",
            str(work / "forces.csv"),
            "--force",
            "--no-progress",
        ],
        "report": ["report", str(frames), "-o", str(work / "report"), "--force", "--no-progress"],
    }
    runs = [("segregation", 1), ("segregation", 2), ("forces", 1), ("report", 1)]
    rows: list[Row] = []
    for name, jobs in runs:
        wall, cpu = _cli(cmds[name], work, jobs)
        key = f"{name}, {jobs} process{'es' if jobs > 1 else ''}"
        raw[f"fullpost/cli/{key}"] = {"wall": wall, "cpu": cpu, "args": cmds[name]}
        rows.append(
            report.row(
                "fullpost",
                "full drum frames (slice)",
                f"drumpost {key} (CPU)",
                cpu,
                "s",
                f"wall {wall:.1f} s; {n_slice} particle + {len(pairs)} pair "
                f"frames; DRUMPOST_JOBS={jobs}",
            )
        )
    cpu = raw["fullpost/cli/report, 1 process"]["cpu"]
    rows.append(
        report.row(
            "fullpost",
            "full case (6 rev)",
            "drumpost report (CPU)",
            cpu + (n_p - n_slice) * tp,
            "s",
            f"slice report + {n_p - n_slice} more frames x read + S",
        )
    )
    return rows


def _disk(pf: dict, frames: Path, raw: dict, n_p: int, n_q: int) -> list[Row]:
    gp = statistics.mean(f["bytes"] for f in pf["particles"])
    gq = statistics.mean(f["bytes"] for f in pf["pairs"])
    txt_p = _text_bytes(frames / pf["particles"][0]["file"])
    txt_q = _text_bytes(frames / pf["pairs"][0]["file"])
    raw["fullpost/disk"] = {
        "particle_gz": gp,
        "pair_gz": gq,
        "particle_text": txt_p,
        "pair_text": txt_q,
        "particle_frames": n_p,
        "pair_frames": n_q,
    }
    scene = "full case (6 rev)"
    rows: list[Row] = []
    rows.append(
        report.row(
            "fullpost",
            "full drum frames (slice)",
            "particle frame, gzip",
            gp / 1e6,
            "MB",
            f"text {txt_p / 1e6:.1f} MB ({txt_p / gp:.1f}x)",
        )
    )
    rows.append(
        report.row(
            "fullpost",
            "full drum frames (slice)",
            "pair frame, gzip",
            gq / 1e6,
            "MB",
            f"text {txt_q / 1e6:.1f} MB ({txt_q / gq:.1f}x), {pf['pairs'][0]['entries']} entries",
        )
    )
    rows.append(
        report.row(
            "fullpost",
            scene,
            "disk per case (gzip, pair schedule)",
            (n_p * gp + n_q * gq) / 1e9,
            "GB",
            f"{n_p} particle frames {n_p * gp / 1e9:.2f} GB + {n_q} pair frames "
            f"{n_q * gq / 1e9:.2f} GB",
        )
    )
    rows.append(
        report.row(
            "fullpost",
            scene,
            "disk per case (text, pairs at every output)",
            n_p * (txt_p + txt_q) / 1e9,
            "GB",
            f"{n_p} x (particle + pair frame)",
        )
    )
    return rows
