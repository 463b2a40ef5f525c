"""Group `lammps`: the pack beside its peer, LAMMPS (Debian's `lammps`, package GRANULAR), on the
full drum's own settled state, in one invocation.

The state (benchkit/fulldrum.case_state) is converted for LAMMPS with the drum axis along z
(LAMMPS' wall/gran cylinder is a zcylinder): (x, y, z) -> (x, -z, y), a rotation, so every
distance and so every neighbour pair is kept; gravity turns with it. Both codes run the same
walls at rest (the pack's scene with `-var rotate 0`), skin, time step (t_c/16) and steps.
Variants: the pack's lsd model on its own contact loop and on LIGGGHTS' generic loop; LAMMPS'
`pair gran/hooke/history` (normal and tangential elements only) and `pair granular` with hooke,
linear_history, rolling sds and twisting marshall (the pack's four elements). Rows: wall time
per step (interleaved repeats, min and median) and instructions per bead-step (callgrind over
the timed loop, Verlet::run in both codes).
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np

from drumpost.atomic import write_text_atomic

from . import callgrind, fulldrum, report
from .config import Config
from .liggghts import run_scene
from .measure import Series, Variant, as_dict, interleave
from .report import Row

SCENES = Path(__file__).resolve().parents[1] / "scenes"
PEER_SCENE = SCENES / "lammps_drum.in"
GROUP = "lammps"
SCENE = "full drum (case state), walls at rest"


def lammps_binary() -> Path | None:
    """Debian's LAMMPS executable (package lammps), or None."""
    found = shutil.which("lmp")
    return Path(found) if found else None


def rotate_state(src: Path, dst: Path) -> None:
    """Rewrite a LIGGGHTS data file (atom_style granular: id type diameter density x y z, and
    Velocities: id vx vy vz wx wy wz) for LAMMPS' atom_style sphere with (x, y, z) -> (x, -z, y)
    applied to positions, velocities, spins and the box."""
    lines = src.read_text().splitlines()
    out: list[str] = []
    section = ""
    box = {}
    for line in lines:
        words = line.split()
        if line.strip() in ("Atoms", "Velocities"):
            section = line.strip()
            out.append("Atoms # sphere" if section == "Atoms" else section)
            continue
        if len(words) == 4 and words[2] in ("xlo", "ylo", "zlo"):
            box[words[2][0]] = (float(words[0]), float(words[1]))
            if words[2] == "zlo":  # all three read: write the turned box
                (zl, zh), (yl, yh) = box["z"], box["y"]
                out += [f"{-zh:.10e} {-zl:.10e} ylo yhi", f"{yl:.10e} {yh:.10e} zlo zhi"]
            elif words[2] == "xlo":
                out.append(line)
            continue
        if section and len(words) == 7:
            a, b, c, d = words[:4]
            if section == "Atoms":
                x, y, z = (float(w) for w in words[4:])
                out.append(f"{a} {b} {c} {d} {x:.10e} {-z:.10e} {y:.10e}")
            else:
                v = np.array(words[1:], dtype=float)
                w = (v[0], -v[2], v[1], v[3], -v[5], v[4])
                out.append(a + " " + " ".join(f"{q:.10e}" for q in w))
            continue
        out.append(line)
    write_text_atomic(dst, "\n".join(out) + "\n")


_DT = re.compile(r"check/timestep/lsd: dt = ([0-9.eE+-]+) s")


def pack_dt(pack: Variant, work: Path) -> float:
    """The time step the pack's scene runs (t_c/16 of its material, from its own log), so that
    LAMMPS takes the same."""
    run_scene(pack.script, {**pack.variables, "nsteps": 0}, work)
    m = _DT.search((work / "log.liggghts").read_text(errors="replace"))
    if not m:
        raise RuntimeError(f"no 'check/timestep/lsd: dt = ...' line in {work / 'log.liggghts'}")
    return float(m.group(1))


def _variants(
    state: Path,
    peer_state: Path,
    nsteps: int,
    lmp: Path,
    work: Path,
    D: float = 0.5,
    thickness: float = 0.015,
) -> list[Variant]:
    """The four variants on one state (peer_state: its rotated copy); D, thickness: the drum."""
    pack = {
        "state": state,
        "D": D,
        "thickness": thickness,
        "model": "lsd",
        "wet": 0,
        "drywalls": 0,
        "walls": "primitive",
        "nsteps": nsteps,
        "steps_per_tc": fulldrum.MEASURED_STEPS_PER_TC,
        "pgrid": "1 1 1",
        "balance": 0,
        "rotate": 0,
        "meshfile": "none",
    }
    fast = Variant("pack lsd", SCENES / "drum_run.in", {**pack, "fast_loop": 1})
    dt = pack_dt(fast, work / "dt")
    peer = {"state": peer_state, "nsteps": nsteps, "dt": dt, "R": 0.5 * D, "thickness": thickness}
    return [
        fast,
        Variant("pack lsd, generic loop", SCENES / "drum_run.in", {**pack, "fast_loop": 0}),
        Variant("lammps gran/hooke/history", PEER_SCENE, {**peer, "model": "hooke"}, binary=lmp),
        Variant("lammps granular", PEER_SCENE, {**peer, "model": "granular"}, binary=lmp),
    ]


def group(cfg: Config, cache: Path, work: Path, raw: dict, rundir: Path | None) -> list[Row]:
    lmp = lammps_binary()
    if lmp is None:
        msg = "not run: LAMMPS not installed (Debian package lammps; make deps installs it)"
        return [report.row(GROUP, SCENE, "skipped", None, "", msg)]
    if skip := fulldrum.skipped(GROUP, rundir):
        return skip
    state = fulldrum.case_state(cache, rundir)
    peer_state = cache / f"{state.stem}_lammps.data"
    if not peer_state.exists():
        rotate_state(state, peer_state)
    variants = _variants(state, peer_state, cfg.full_steps, lmp, work / GROUP)
    series = interleave(variants, cfg.full_reps, work / GROUP, desc="pack vs LAMMPS")
    raw[f"{GROUP}/wall"] = as_dict(series)
    rows = _wall_rows(series)
    counts = {}
    for v in variants:
        c = callgrind.count(
            v.script,
            {**v.variables, "nsteps": cfg.full_cg_steps},
            work / GROUP / "cg" / v.name,
            binary=v.binary,
        )
        counts[v.name] = c
        rows.append(
            report.row(
                GROUP,
                SCENE,
                f"{v.name}: instructions per bead-step",
                c["ir_per_step"] / max(c["atoms"], 1),
                "instr",
                f"callgrind, {c['steps']} steps, {c['atoms']} beads, {c['neighbors']} neighbours",
            )
        )
    raw[f"{GROUP}/callgrind"] = counts
    return rows


def _wall_rows(series: dict[str, Series]) -> list[Row]:
    rows: list[Row] = []
    ref = series.get("pack lsd")
    for name, s in series.items():
        if not s.ok:
            rows.append(
                report.row(
                    GROUP, SCENE, f"{name} time per step", None, "s/step", f"failed: {s.error}"
                )
            )
            continue
        sm = s.summary()
        rows.append(
            report.row(
                GROUP,
                SCENE,
                f"{name} time per step",
                sm["loop_min"] / s.steps,
                "s/step",
                f"min of {sm['reps']}, median {sm['loop_median'] / s.steps:.4g}; "
                f"{s.atoms} beads, {s.steps} steps, {s.neighbors} neighbours",
            )
        )
        if ref is not None and ref.ok and name != "pack lsd":
            rows.append(
                report.row(
                    GROUP,
                    SCENE,
                    f"{name} / pack lsd, time per step",
                    min(s.loop) / min(ref.loop),
                    "x",
                    "min/min of interleaved runs",
                )
            )
    return rows
