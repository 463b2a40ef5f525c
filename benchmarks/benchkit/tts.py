"""Time to solution of one full-scene case (6 revolutions = 360 s at 1 rpm) from the committed
measurements: the quiet 1-rank time per rotating step of the full drum (`fullmpi` group), the
measured 1 -> 2 rank speedup (`fullmpi`), the work model's efficiency on 16 and 64 ranks
(`scaling` group: mixed bed inclined 30 deg, `fix balance/slab`, slabs along x) and the number
of steps of a setting,

    steps = 360 s / dt,   dt = t_c(k_n) / steps_per_tc,   t_c = pi / omega_d,
    hours(P) = steps x t_step(1 rank) / (P E(P)) / 3600.

The time per step is the one measured at dt = t_c/16 (`fullmpi`); a larger dt moves the beads
further per step, so the neighbour list is rebuilt more often (5 % of the step at t_c/16), and
the rows of larger steps are lower bounds by up to that much per doubling of dt. A setting's
accuracy is what the ensemble study (`studies report`) says of it: its verdict is printed
in the row.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Mapping, Sequence

from studies.casevars import case_float
from studies.choice import choose, verdicts
from studies.config import KN_SEED, RESTITUTION, Setting, Study
from studies.timestep import damping_ratio, steps_per_contact_time

from . import report

ROTATION_S = 360.0  # 6 revolutions at 1 rpm (the paper)
PERIOD_S = 60.0  # one revolution of the 500 mm drum at 1 rpm


def _case_setting() -> tuple[float, float]:
    """(steps_per_tc, k_n [N/m]) of the full preset by the cases' defaults (D = D_seed)."""
    return case_float("steps_per_tc", "full"), case_float("kn_seed", "full")


def case_dt(
    kn: float | None = None,
    steps_per_tc: float | None = None,
) -> float:
    """The cases' time step (cases/drum_common.in): small-small contact time / steps_per_tc,
    t_c = pi / (omega0 sqrt(1 - zeta^2)), m* = m_small / 2 (d_small, density and restitution
    of the cases); k_n and steps_per_tc default to the full preset's."""
    spt_case, kn_case = _case_setting()
    kn = kn_case if kn is None else kn
    steps_per_tc = spt_case if steps_per_tc is None else steps_per_tc
    mstar = 0.5 * case_float("density") * math.pi / 6.0 * case_float("d_small") ** 3
    zeta = damping_ratio(RESTITUTION)
    w0 = math.sqrt(kn / mstar)
    return math.pi / (w0 * math.sqrt(1.0 - zeta**2)) / steps_per_tc


def _value(rows: Sequence[Mapping], group: str, quantity: str, scene: str = "") -> float | None:
    for r in rows:
        if r["group"] == group and r["quantity"] == quantity and scene in str(r["scene"]):
            return None if r["value"] is None else float(r["value"])
    return None


def _efficiency(rows: Sequence[Mapping], ranks: int) -> float | None:
    return _value(
        rows, "scaling", f"{ranks} ranks grid {ranks} 1 1", "mixed bed, inclined 30 deg, fix bal"
    )


def _verdict(ensemble: Path, fraction: float, kn_factor: float) -> str:
    """The ensemble study's verdict on a setting per case, e.g. 'dry: no (KE), wet: pending'."""
    got = verdicts(ensemble, ("dry", "wet"))
    name = Setting(fraction, kn_factor).name
    out = [
        f"{case}: {v[1]} ({v[0]} members)" if (v := got[case].get(name)) else f"{case}: not run yet"
        for case in got
    ]
    return "within the noise: " + ", ".join(out)


def hours(t_step: float | None, steps: float, speed: float | None) -> float | None:
    """Hours of `steps` at `t_step` per step on one core, run `speed` times faster."""
    return None if t_step is None or speed is None else steps * t_step / speed / 3600.0


def _h(v: float | None) -> str:
    return "n/a" if v is None else (f"{v:.2g} h" if v < 10 else f"{v:.0f} h")


RANKS = (1, 2, 16, 64)


def table_of(rows: Sequence[Mapping], fraction: float | None, kn_factor: float) -> dict:
    """Steps per case and hours per (ranks, case) of one setting (None = the cases' default):
    1 core, 2 cores at the measured speedup, 16 and 64 cores at ranks x E of the work model."""
    t1 = {c: _value(rows, "fullmpi", f"lsd_{c}_np1 time per step") for c in ("dry", "wet")}
    s2 = {c: _value(rows, "fullmpi", f"lsd {c} speedup 1 -> 2 ranks") for c in ("dry", "wet")}
    e = {p: _efficiency(rows, p) for p in (16, 64)}
    spt_case, kn_case = _case_setting()
    kn = kn_case if fraction is None else KN_SEED * kn_factor
    spt = spt_case if fraction is None else _steps_per_tc(fraction)
    steps = ROTATION_S / case_dt(kn=kn, steps_per_tc=spt)
    speed = {1: dict.fromkeys(t1, 1.0), 2: s2}
    for p in (16, 64):
        speed[p] = dict.fromkeys(t1, p * e[p] if e[p] else None)
    h = {(p, c): hours(t1[c], steps, speed[p][c]) for p in RANKS for c in t1}
    return {"kn": kn, "steps_per_tc": spt, "steps": steps, "hours": h, "E": e}


def markdown(
    rows: Sequence[Mapping], ensemble: Path, settings: Sequence[tuple[float, float]]
) -> str:
    """The table: the cases' default and one line per (dt / t_crit, k_n factor) setting of the
    ensemble study in `ensemble` (its verdicts), hours on 1, 2, 16 and 64 cores, dry / wet."""
    e = {p: _efficiency(rows, p) for p in (16, 64)}
    head = (
        "| setting | steps per case | 1 core dry / wet | 2 cores (measured) dry / wet "
        f"| 16 cores (E = {_fmt_e(e[16])}) dry / wet | 64 cores (E = {_fmt_e(e[64])}) dry / wet |"
    )
    lines = [head, "|---|---|---|---|---|---|"]
    for fraction, kn_factor in [(None, 1.0), *settings]:
        t = table_of(rows, fraction, kn_factor)
        if fraction is None:
            name = f"t_c/{t['steps_per_tc']:.4g}, k_n = {t['kn']:g} N/m (cases' default)"
        else:
            verdict = _verdict(ensemble, fraction, kn_factor)
            name = f"{fraction:g} t_crit, k_n = {t['kn']:g} N/m ({verdict})"
        cells = [name, f"{t['steps']:.3g}"]
        for p in RANKS:
            cells.append(" / ".join(_h(t["hours"][(p, c)]) for c in ("dry", "wet")))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _fmt_e(v: float | None) -> str:
    return "n/a" if v is None else f"{v:.2f}"


def _steps_per_tc(fraction: float) -> float:
    return steps_per_contact_time(fraction, RESTITUTION)


def result_rows(rows: Sequence[Mapping], ensemble: Path, study: Study) -> list[report.Row]:
    """results.json rows (group `tts`): the setting the ensemble study chooses, its steps per
    case and hours on 16 and 64 cores, next to the cases' default."""
    c = choose(ensemble, study)
    out = []
    for label, fraction, factor in (
        ("cases' default", None, 1.0),
        (
            "chosen setting",
            *((c.setting.fraction, c.setting.kn_factor) if c.setting else (None, 1.0)),
        ),
    ):
        t = table_of(rows, fraction, factor)
        what = (
            f"dt = t_c/{t['steps_per_tc']:.4g}, k_n = {t['kn']:g} N/m"
            if fraction is None
            else f"dt = {fraction:g} t_crit, k_n = {t['kn']:g} N/m"
        )
        scene = f"full case (6 rev), {label}"
        detail = what + (f"; {study.name}: {c.reason}" if label == "chosen setting" else "")
        if label == "chosen setting" and c.undecided:
            detail += f"; cheaper settings not finished: {', '.join(c.undecided)}"
        out.append(report.row("tts", scene, "steps per case", t["steps"], "steps", detail))
        if label == "chosen setting":
            out += _per_revolution(t, scene)
        for p in (16, 64):
            for case in ("dry", "wet"):
                out.append(
                    report.row(
                        "tts",
                        scene,
                        f"{case} hours on {p} cores",
                        t["hours"][(p, case)],
                        "h",
                        f"E({p}) = {_fmt_e(t['E'][p])} (work model), 1-rank step of fullmpi",
                    )
                )
    return out


def _per_revolution(t: dict, scene: str) -> list[report.Row]:
    """Hours per revolution of the full drum on 1 and 2 ranks (the 1-rank step of fullmpi, the
    measured 1 -> 2 rank speedup), dry and wet: the cost of the paper's drum run here."""
    revs = ROTATION_S / PERIOD_S
    return [
        report.row(
            "tts",
            scene,
            f"{case} hours per revolution on {p} rank{'s' if p > 1 else ''}",
            None if t["hours"][(p, case)] is None else t["hours"][(p, case)] / revs,
            "h",
            f"{revs:g} revolutions per case; 1-rank step and 1 -> 2 rank speedup of fullmpi "
            "(104,453 beads)",
        )
        for p in (1, 2)
        for case in ("dry", "wet")
    ]
