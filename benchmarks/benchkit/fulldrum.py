"""The paper's full drum (D = 500 mm, L = 15 mm, 92,847 + 11,606 beads) measured from the case's
own settled state.

The state is the particle dump at the start of rotation of a real case run
(`cases/drum_dry.in -var preset full -var revolutions 0`: insertion, fall and settling exactly as
a user's run; about an hour of one core), converted once into a data file. Every timed variant
starts from that file: the pack's models and stock, dry and wet, on 1 and 2 ranks
(`benchmarks/scenes/drum_run.in`, the cases' geometry, models and time step, rotating).
The fill + settle cost is read from the case run's own log.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from . import callgrind, report, states
from .config import Config
from .liggghts import SCENES
from .measure import Variant, as_dict, interleave
from .report import Row

# dt of every full-drum measurement (full, fullcg, fullmpi, scaling): t_c / 16, kept fixed so
# that the measured rows stay comparable when the cases' default changes
MEASURED_STEPS_PER_TC = 16

N_SMALL, N_LARGE = states.SEED_N_SMALL, states.SEED_N_LARGE
CASE_COMMAND = (
    "build/liggghts -in cases/drum_dry.in -var preset full -var revolutions 0 "
    "-var dump_ext dump -var rundir runs/full_settle"
)

# (name, model, wet, dry walls, ranks, walls, fast_loop, liquid_migration): stock easo cannot
# take wet walls in LIGGGHTS 3.8.0 and segfaults on primitive walls, so stock wet runs on the dry
# mesh; the lsd rows run the pack's contact loop (fast_loop 1), the *_generic rows LIGGGHTS'
# generic loop, the *_migration row moves the liquid (docs/liquid-bridge.md, "Liquid migration")
VARIANTS = (
    ("lsd_dry_np1", "lsd", 0, 0, 1, "primitive", 1, 0),
    ("lsd_dry_np1_generic", "lsd", 0, 0, 1, "primitive", 0, 0),
    ("stock_dry_np1", "stock", 0, 0, 1, "primitive", 1, 0),
    ("lsd_wet_np1", "lsd", 1, 0, 1, "primitive", 1, 0),
    ("lsd_wet_np1_generic", "lsd", 1, 0, 1, "primitive", 0, 0),
    ("lsd_wet_np1_migration", "lsd", 1, 0, 1, "primitive", 1, 1),
    ("stock_wet_np1", "stock", 1, 1, 1, "mesh", 1, 0),
    ("lsd_dry_np1_mesh", "lsd", 0, 0, 1, "mesh", 1, 0),
    ("lsd_wet_np1_mesh", "lsd", 1, 0, 1, "mesh", 1, 0),
    ("lsd_dry_np2", "lsd", 0, 0, 2, "primitive", 1, 0),
    ("lsd_wet_np2", "lsd", 1, 0, 2, "primitive", 1, 0),
)

# callgrind buckets: inclusive instructions of these functions inside Verlet::run (first match
# of each pattern in callgrind_annotate's inclusive listing)
BUCKETS = (
    ("pair loop (particle contacts)", r"PairGran::compute\(int, int\)"),
    ("wall contacts (mesh or primitive)", r"FixWallGran::post_force\(int\)"),
    ("mesh neighbour list", r"FixNeighlistMesh::pre_force\(int\)"),
    ("particle neighbour build", r"Neighbor::build\(int\)"),
    ("move/mesh (rotation of the mesh)", r"FixMoveMesh::(initial|final)_integrate"),
    ("integration nve/sphere", r"FixNVESphere::(initial|final)_integrate"),
    ("gravity", r"FixGravity::post_force"),
    ("contact history bookkeeping", r"FixContactHistory\w*::"),
    ("comm (ghosts, exchange)", r"Comm::(forward_comm|reverse_comm|exchange|borders)\(\)"),
    ("fix check/timestep/lsd", r"FixCheckTimestepLsd::"),
    ("fix balance/slab", r"FixBalanceSlab::"),
    ("atom sorting", r"Atom::sort\(\)"),
    ("outputs (thermo, computes, dumps)", r"Output::write\("),
)


def skipped(group: str, rundir: Path | None) -> list[Row]:
    """No settled full case run given: say so (stderr, and the one 'skipped' result row returned)
    instead of guessing; [] when there is a run to measure."""
    if rundir is not None:
        return []
    msg = f"not run: needs --full-from RUN_FOLDER, a settled full case run ({CASE_COMMAND})"
    print(f"benchmarks: group {group} {msg}", file=sys.stderr)
    return [report.row(group, "full drum (case state)", "skipped", None, "", msg)]


def case_state(cache: Path, rundir: Path) -> Path:
    """Data file of the settled full drum from a case run folder (its particles_0.dump)."""
    dump = rundir / "particles_0.dump"
    if not dump.exists():
        raise FileNotFoundError(
            f"{dump} not found: the full-drum state comes from a real case run; make it once with\n"
            f"  {CASE_COMMAND}\n(about 1 h of one core) and pass --full-from runs/full_settle"
        )
    state = cache / f"drum_full_case_{_dump_tag(dump)}.data"
    if not state.exists():
        tmp = state.with_suffix(".tmp")
        states.write_data_from_dump(dump, tmp)
        tmp.rename(state)
    return state


def _dump_tag(dump: Path) -> str:
    import hashlib

    h = hashlib.sha256()
    with dump.open("rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()[:10]


_LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
_SETTLED = re.compile(r"drum: settled at t = ([0-9.eE+-]+) s")
_PHI = re.compile(r"drum: reached packing fraction ([0-9.eE+-]+)")
_FILL = re.compile(r"drum: reached fill fraction ([0-9.eE+-]+)")


def settle_cost(rundir: Path) -> dict[str, float]:
    """Fill + settle of the case run: wall seconds (sum of LIGGGHTS loop times before the
    rotation), steps, simulated settling time, packing and fill fraction reached."""
    text = (rundir / "log.liggghts").read_text(errors="replace")
    settled = _SETTLED.search(text)
    if not settled:
        raise ValueError(f"{rundir / 'log.liggghts'}: no 'drum: settled' line (run not settled)")
    before = text[: text.find("drum: settled")]
    loops = [(float(m.group(1)), int(m.group(3))) for m in _LOOP.finditer(before)]
    procs = {int(m.group(2)) for m in _LOOP.finditer(before)}
    out = {
        "wall_s": sum(t for t, _ in loops),
        "steps": float(sum(n for _, n in loops)),
        "t_settled_s": float(settled.group(1)),
        "procs": float(max(procs or {1})),
    }
    for key, rx in (("packing", _PHI), ("fill", _FILL)):
        m = rx.search(text)
        if m:
            out[key] = float(m.group(1))
    return out


def _variants(state: Path, mesh: Path, nsteps: int) -> list[Variant]:
    out = []
    for name, model, wet, drywalls, np, walls, fast_loop, migration in VARIANTS:
        v = {
            "fast_loop": fast_loop,
            "liquid_migration": migration,
            "state": state,
            "D": 0.5,
            "meshfile": mesh,
            "model": model,
            "wet": wet,
            "drywalls": drywalls,
            "walls": walls,
            "nsteps": nsteps,
            "steps_per_tc": MEASURED_STEPS_PER_TC,
            "pgrid": "1 1 1" if np == 1 else "* 1 1",
            "balance": 1 if np > 1 else 0,
        }
        out.append(Variant(name, SCENES / "drum_run.in", v, np))
    return out


def group(cfg: Config, cache: Path, work: Path, raw: dict, rundir: Path | None) -> list[Row]:
    """Wall time per step (interleaved), µs per bead-step, 1 -> 2 rank speedup, fill + settle."""
    if skip := skipped("full", rundir):
        return skip
    state = case_state(cache, rundir)
    mesh = states.drum_mesh(cache, 0.5)
    series = interleave(
        _variants(state, mesh, cfg.full_steps), cfg.full_reps, work / "full", desc="full drum"
    )
    raw["full"] = as_dict(series)
    raw["full/state"] = str(rundir)
    rows: list[Row] = []
    per_step = {}
    for name, s in series.items():
        if not s.ok:
            rows.append(
                report.row(
                    "full", "full drum (case state)", name, None, "s/step", f"failed: {s.error}"
                )
            )
            continue
        per_step[name] = min(s.loop) / s.steps
        rows.append(
            report.row(
                "full",
                "full drum (case state)",
                f"{name} time per step",
                per_step[name],
                "s/step",
                f"min of {len(s.loop)}; {s.atoms} beads, {s.steps} steps, "
                f"{s.neigh_builds} neighbour builds, atoms max/ave {s.imbalance:.2f}",
            )
        )
        rows.append(
            report.row(
                "full",
                "full drum (case state)",
                f"{name} per bead-step",
                1e6 * per_step[name] * s.np / s.atoms,
                "us core",
                f"{s.np} rank(s) x wall time / (beads x steps)",
            )
        )
    for wet in ("dry", "wet"):
        a, b = per_step.get(f"lsd_{wet}_np1"), per_step.get(f"lsd_{wet}_np2")
        if a and b:
            rows.append(
                report.row(
                    "full",
                    "full drum (case state)",
                    f"lsd {wet} 1 -> 2 ranks speedup",
                    a / b,
                    "x",
                    "min/min of interleaved runs, fix balance/slab on",
                )
            )
    cost = settle_cost(rundir)
    raw["full/settle"] = cost
    rows.append(
        report.row(
            "full",
            "full drum (case run)",
            "fill + settle wall time",
            cost["wall_s"] / 3600.0,
            "h",
            f"{cost['procs']:.0f} rank(s), {cost['steps']:.0f} steps, settled at "
            f"t = {cost['t_settled_s']:.3g} s, packing {cost.get('packing', float('nan')):.3f}, "
            f"fill {cost.get('fill', float('nan')):.3f}",
        )
    )
    return rows


def breakdown(cfg: Config, cache: Path, work: Path, raw: dict, rundir: Path | None) -> list[Row]:
    """Callgrind instructions by function over a few rotating steps (1 rank), dry and wet."""
    if skip := skipped("fullcg", rundir):
        return skip
    rows: list[Row] = []
    state = case_state(cache, rundir)
    mesh = states.drum_mesh(cache, 0.5)
    for v in _variants(state, mesh, cfg.full_cg_steps):
        if v.np != 1 or v.variables["model"] != "lsd":
            continue
        res = callgrind.count(v.script, v.variables, work / "fullcg" / v.name, annotate=True)
        ir, steps, atoms = res["instructions"], res["steps"], res["atoms"]
        raw[f"fullcg/{v.name}"] = res
        rows.append(
            report.row(
                "fullcg",
                v.name,
                "instructions per bead-step",
                ir / (steps * atoms),
                "instr",
                f"{steps} steps, {atoms} beads",
            )
        )
        shares = bucket_shares(work / "fullcg" / v.name / "callgrind_annotate.txt", ir)
        neighbors = res.get("neighbors")
        if neighbors:
            rows.append(
                report.row(
                    "fullcg",
                    v.name,
                    "pair loop per neighbour-list entry",
                    dict(shares)[BUCKETS[0][0]] * ir / (steps * neighbors),
                    "instr",
                    f"{neighbors} entries (LIGGGHTS' 'Total # of neighbors', half list)",
                )
            )
        for label, share in shares:
            rows.append(
                report.row(
                    "fullcg",
                    v.name,
                    label,
                    100.0 * share,
                    "%",
                    "inclusive instructions inside Verlet::run",
                )
            )
    return rows + _migration_cost(raw)


def _migration_cost(raw: dict) -> list[Row]:
    """Instructions of the wet step with liquid migration over the static film's (same state,
    steps and loop)."""
    a, b = raw.get("fullcg/lsd_wet_np1"), raw.get("fullcg/lsd_wet_np1_migration")
    if not a or not b:
        return []
    ratio = (b["instructions"] / b["steps"]) / (a["instructions"] / a["steps"])
    detail = "instructions per step, lsd_wet_np1_migration / lsd_wet_np1"
    return [report.row("fullcg", "wet", "liquid migration / static film", ratio, "x", detail)]


def bucket_shares(annotate: Path, total: int) -> list[tuple[str, float]]:
    lines = annotate.read_text(errors="replace").splitlines()
    out = []
    for label, pattern in BUCKETS:
        rx = re.compile(pattern)
        ir = 0
        for ln in lines:
            m = re.match(r"^\s*([\d,]+)\s+(?:\([^)]*\)\s+)?(\S.*)$", ln)
            if m and rx.search(m.group(2)):
                ir += int(m.group(1).replace(",", ""))
        out.append((label, ir / total if total else 0.0))
    return out
