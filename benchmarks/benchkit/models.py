"""Groups `models`, `callgrind` and `tune`: the pack's contact models beside stock LIGGGHTS
3.8.0's on the settled bidisperse bed and the demo drum (wall time, instructions, neighbour
settings)."""

from __future__ import annotations

from pathlib import Path

from . import callgrind, report, states
from .config import Config
from .liggghts import SCENES
from .measure import Variant, as_dict, interleave, ratio
from .report import Row

# contact-model variants: (name, model, wet, dry walls, liquid migration). Stock easo segfaults
# on walls in LIGGGHTS 3.8.0, so its walls are dry, and liquid_bridge is compared with it on dry
# walls too; lsd_wet_migration moves the liquid (docs/liquid-bridge.md, "Liquid migration").
MODEL_VARIANTS = (
    ("lsd_dry", "lsd", 0, 0, 0),
    ("stock_dry", "stock", 0, 0, 0),
    ("lsd_wet", "lsd", 1, 0, 0),
    ("lsd_wet_drywalls", "lsd", 1, 1, 0),
    ("stock_wet", "stock", 1, 1, 0),
    ("lsd_wet_migration", "lsd", 1, 0, 1),
)
# (numerator, denominator, quantity, target)
COMPARISONS = (
    ("lsd_dry", "stock_dry", "dry lsd / stock hooke+history+epsd2", "<= 1.0 (goal 0.9)"),
    ("lsd_wet_drywalls", "stock_wet", "wet liquid_bridge / stock easo (dry walls)", "<= 1.0"),
    ("lsd_wet", "lsd_dry", "wet / dry (lsd + liquid_bridge)", "<= 1.3"),
    ("stock_wet", "stock_dry", "wet / dry (stock easo)", "info"),
    ("lsd_wet_migration", "lsd_wet", "liquid migration / static film", "<= 1.15"),
)


def model_vars(model: str, wet: int, drywalls: int, migration: int) -> dict[str, object]:
    """The scene variables of one contact-model variant."""
    return {"model": model, "wet": wet, "drywalls": drywalls, "liquid_migration": migration}


def scenes(cfg: Config, cache: Path, which: str) -> dict[str, tuple[Path, dict[str, object]]]:
    """Scene script and base variables of the bed and (unless quick) the demo drum."""
    out: dict[str, tuple[Path, dict[str, object]]] = {}
    if which in ("bed", "both"):
        bed = states.bed_state(cache, cfg.bed_n_large, cfg.bed_t_settle)
        out["bed"] = (SCENES / "bed_run.in", {"state": bed, "nsteps": cfg.bed_steps})
    if which in ("demo", "both") and cfg.demo:
        demo = states.demo_state(cache)
        pv = states.preset_values("demo")  # the demo preset's drum and time step
        out["demo"] = (
            SCENES / "drum_run.in",
            {
                "state": demo,
                "D": pv["D"],
                "steps_per_tc": pv["steps_per_tc"],
                "meshfile": states.drum_mesh(cache, pv["D"]),
                "nsteps": cfg.demo_steps,
            },
        )
    return out


def group_models(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    rows: list[Row] = []
    for scene, (script, base) in scenes(cfg, cache, "both").items():
        variants = [Variant(n, script, {**base, **model_vars(*v)}) for n, *v in MODEL_VARIANTS]
        reps = cfg.bed_reps if scene == "bed" else cfg.reps
        series = interleave(variants, reps, work / "models" / scene, desc=f"models {scene}")
        raw[f"models/{scene}"] = as_dict(series)
        for name, s in series.items():
            if not s.ok:
                rows.append(
                    report.row(
                        "models", scene, f"{name} loop time", None, "s", f"failed: {s.error}"
                    )
                )
                continue
            sm = s.summary()
            rows.append(
                report.row(
                    "models",
                    scene,
                    f"{name} loop time (min)",
                    sm["loop_min"],
                    "s",
                    f"median {sm['loop_median']:.4g} s, "
                    f"{s.reps if hasattr(s, 'reps') else len(s.loop)} reps, "
                    f"{s.steps} steps x {s.atoms} atoms, {sm['us_per_atom_step']:.3g} us/atom-step",
                )
            )
        for num, den, q, target in COMPARISONS:
            r = ratio(series[num], series[den])
            if "error" in r:
                rows.append(
                    report.row("models", scene, q, None, "x", f"target {target}; {r['error']}")
                )
            else:
                rows.append(
                    report.row(
                        "models",
                        scene,
                        q,
                        r["paired_median"],
                        "x",
                        f"target {target}; paired min {r['paired_min']:.3f}, max "
                        f"{r['paired_max']:.3f}, min/min {r['min_over_min']:.3f}, "
                        f"med/med {r['median_over_median']:.3f}, {r['reps']} reps",
                    )
                )
            raw[f"models/{scene}/{num}:{den}"] = r
    return rows


def group_callgrind(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    if not callgrind.available():
        return [report.row("callgrind", "-", "instructions", None, "", "valgrind not installed")]
    rows: list[Row] = []
    steps = {"bed": cfg.cg_bed_steps, "demo": cfg.cg_demo_steps}
    for scene, (script, base) in scenes(cfg, cache, "both").items():
        counts: dict[str, dict] = {}
        for name, *v in MODEL_VARIANTS:
            try:
                counts[name] = callgrind.count(
                    script,
                    {**base, **model_vars(*v), "nsteps": steps[scene]},
                    work / "callgrind" / scene / name,
                    annotate=True,
                )
            except Exception as exc:  # a variant the binary cannot run
                counts[name] = {"error": str(exc).splitlines()[0][:200]}
            c = counts[name]
            if "error" in c:
                rows.append(
                    report.row(
                        "callgrind",
                        scene,
                        f"{name} instructions/step",
                        None,
                        "Ir",
                        f"failed: {c['error']}",
                    )
                )
            else:
                rows.append(
                    report.row(
                        "callgrind",
                        scene,
                        f"{name} instructions/step",
                        c["ir_per_step"],
                        "Ir",
                        f"{c['steps']} steps x {c['atoms']} atoms, "
                        f"{c['ir_per_step'] / c['atoms']:.0f} Ir/atom-step, "
                        f"{c['neighbors']} neighbour pairs",
                    )
                )
        for num, den, q, target in COMPARISONS:
            a, b = counts.get(num, {}), counts.get(den, {})
            if "ir_per_step" in a and "ir_per_step" in b:
                rows.append(
                    report.row(
                        "callgrind",
                        scene,
                        q,
                        a["ir_per_step"] / b["ir_per_step"],
                        "x",
                        f"target {target}; instruction ratio",
                    )
                )
        raw[f"callgrind/{scene}"] = counts
        if scene == "demo":
            rows += _callgrind_tune(
                script,
                {**base, "model": "lsd", "wet": 0, "nsteps": 5 * steps[scene]},
                work / "callgrind" / "tune",
                raw,
            )
    return rows


def _callgrind_tune(script: Path, base: dict, work: Path, raw: dict) -> list[Row]:
    """Instructions per step of the neighbour settings on the rotating demo drum (lsd dry);
    enough steps for several list builds (the demo rebuilds every ~100 steps)."""
    opts = {
        "skin_0.5mm": {},
        "skin_0.25mm": {"skin": 0.00025},
        "skin_1mm": {"skin": 0.001},
        "sort_off": {"sortfreq": 0},
    }
    counts = {k: callgrind.count(script, {**base, **v}, work / k) for k, v in opts.items()}
    raw["callgrind/tune"] = counts
    ref = counts["skin_0.5mm"]["ir_per_step"]
    return [
        report.row(
            "callgrind",
            "demo",
            f"tune {k} / skin_0.5mm",
            c["ir_per_step"] / ref,
            "x",
            f"{c['ir_per_step']:.4g} Ir/step, "
            f"{c['neigh_builds']} builds in {c['steps']} steps, {c['neighbors']} pairs",
        )
        for k, c in counts.items()
    ]


def group_tune(cfg: Config, cache: Path, work: Path, raw: dict) -> list[Row]:
    sc = scenes(cfg, cache, "both")
    scene = "demo" if "demo" in sc else "bed"
    script, base = sc[scene]
    b = {**base, "model": "lsd", "wet": 0, "nsteps": cfg.tune_steps}
    options = {
        "default": {},
        "skin_0.25mm": {"skin": 0.00025},
        "skin_1mm": {"skin": 0.001},
        "multi": {"nstyle": "multi"},
        "binsize_2.5mm": {"binsize": 0.0025},
        "sort_off": {"sortfreq": 0},
        "sort_100": {"sortfreq": 100},
    }
    variants = [Variant(k, script, {**b, **v}) for k, v in options.items()]
    series = interleave(variants, cfg.tune_reps, work / "tune" / scene, desc=f"tune {scene}")
    raw[f"tune/{scene}"] = as_dict(series)
    rows: list[Row] = []
    for name in options:
        s = series[name]
        if not s.ok:
            rows.append(report.row("tune", scene, f"{name}", None, "x", f"failed: {s.error}"))
            continue
        r = ratio(s, series["default"])
        sm = s.summary()
        rows.append(
            report.row(
                "tune",
                scene,
                f"{name} / default",
                r["paired_median"],
                "x",
                f"{options[name] or 'skin 0.5 mm, bin, sort 1000'}; min {sm['loop_min']:.4g} s, "
                f"{s.neigh_builds} builds, {s.neighbors} pairs, "
                f"neigh {sm['parts_median'].get('Neigh', 0):.3g} s",
            )
        )
    return rows
