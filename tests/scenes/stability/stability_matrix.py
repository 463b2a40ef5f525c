"""Stiff and extreme stability matrix of the pack's contact models (docs/stability.md).

One factor at a time around a base case (not the full cartesian product): two glass spheres
(r1 = 1 mm, 2500 kg/m^3) collide head-on at 0.1 m/s relative speed with k_n = 1e3 N/m, e = 0.95,
mu_s = 0.35, mu_r = 5e-4, dry; each row changes one factor (k_n, radius ratio, restitution,
wall instead of sphere 2, an oblique impact, and for the wet rows viscosity, d_min, contact
angle). Every row runs at dt = 0.5x and 2x the largest safe step that this module predicts from
the closed forms of docs/stability.md (written again here in numpy, independently of
kernels/critical_timestep.h and of the fix).

Run as a script to print the table of outcomes for the docs:
    .venv/bin/python tests/scenes/stability/stability_matrix.py [--markdown]
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import tempfile
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[2]
RHO = 2500.0
SKIN = 0.0005  # neighbor skin of contact.in [m]
SPRING_FRACTION = (
    0.2  # fix check/timestep/lsd default (the bridge's viscous dashpot is implicit: no term)
)
# Energy tolerance of an elastic collision at dt <= 0.1 t_crit: the velocity-Verlet map of a
# linear spring gives |KE_out/KE_in - 1| <= 0.9 % over all phases of contact onset within a
# step (docs/stability.md, "Why 0.2"); 1.5 % leaves room for the onset phase of this scene.
ELASTIC_TOL = 0.015
# Dissipative elements: the energy must never rise above its start value; the Verlet
# estimate of the stored spring energy at full steps gives 0.00 % excess in the same scan.
DISSIPATIVE_TOL = 0.002
GAMMA = 0.0209  # surface tension of the wet rows [N/m] (cases' PDMS value)
CONTENT = 0.03  # liquid content of the wet rows (the paper: 3 %)


def liggghts_bin() -> Path:
    return Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts"))


# ----------------------------------------------------------------------------- predictions
def damping_ratio(e: float) -> float:
    """Damping ratio of the linear oscillator with restitution e (Schwager & Poeschel 2007)."""
    if e >= 1.0:
        return 0.0
    log_e = math.log(e)
    return -log_e / math.sqrt(math.pi**2 + log_e * log_e)


def critical_step(k: float, c: float, m: float) -> float:
    """Largest stable step of m x'' = -k x - c x' under velocity Verlet: k h^2 + 2 c h = 4 m."""
    if k <= 0.0 and c <= 0.0:
        return math.inf
    if k <= 0.0:
        return 2.0 * m / c
    return (-c + math.sqrt(c * c + 4.0 * k * m)) / k


def sphere_mass(r: float) -> float:
    return RHO * 4.0 / 3.0 * math.pi * r**3


@dataclass(frozen=True)
class Row:
    label: str
    factor: str
    kn: float = 1e3
    ratio: float = 1.0
    e: float = 0.95
    wall: bool = False
    oblique: bool = False
    mus: float = 0.35
    mur: float = 5e-4
    kt_ratio: float = 0.0  # k_t / k_n; 0 = the model's default 2/7
    bridge: bool = False
    mu: float = 0.1  # Pa s (wet rows)
    dmin: float = 1e-5  # m
    theta_deg: float = 0.0
    r1: float = 1e-3
    v0: float = 0.05  # m/s, each sphere
    w0: float = 0.0  # rad/s, initial spin of sphere 1 about z (wall rows)

    @property
    def r2(self) -> float:
        return self.ratio * self.r1


@dataclass
class Term:
    name: str
    types: str
    t_crit: float
    fraction: float

    @property
    def safe(self) -> float:
        return self.fraction * self.t_crit


def predicted_terms(row: Row) -> list[Term]:
    """The elements fix check/timestep/lsd must see in contact.in for this row."""
    m = {1: sphere_mass(row.r1)}
    r = {1: row.r1}
    if not row.wall:
        m[2], r[2] = sphere_mass(row.r2), row.r2
    pairs = [(1, 1, False)] + ([] if row.wall else [(1, 2, False), (2, 2, False)])
    if row.wall:
        pairs.append((1, 2, True))
    zeta = damping_ratio(row.e)
    terms = []
    for i, j, wall in pairs:
        meff = m[i] if wall else m[i] * m[j] / (m[i] + m[j])
        rstar = r[i] if wall else r[i] * r[j] / (r[i] + r[j])
        types = f"atom type {i} - wall type {j}" if wall else f"atom types {i}-{j}"
        cn = 2.0 * zeta * math.sqrt(row.kn * meff)
        terms.append(
            Term("normal spring-dashpot", types, critical_step(row.kn, cn, meff), SPRING_FRACTION)
        )
        # tangential: k_t (default 2/7 k_n) on m_t = 2/7 m*; with the default it has exactly the
        # normal element's step (and the check names the normal element first)
        if row.mus > 0.0 and row.kt_ratio > 0.0:
            kt, mt = row.kt_ratio * row.kn, 2.0 / 7.0 * meff
            terms.append(
                Term(
                    "tangential spring-dashpot",
                    types,
                    critical_step(kt, 2.0 * zeta * math.sqrt(kt * mt), mt),
                    SPRING_FRACTION,
                )
            )
        # rolling / twisting: k = 2.25 mu^2 R*^2 k_n on the couple inertia 2/5 J
        ai = m[i] * r[i] ** 2
        J = ai if wall else ai * m[j] * r[j] ** 2 / (ai + m[j] * r[j] ** 2)
        k_rot = 2.25 * row.mur**2 * rstar**2 * row.kn
        if k_rot > 0.0:
            for name, inertia_factor in (
                ("rolling spring-dashpot", 1.4),
                ("twisting spring-dashpot", 0.4),
            ):
                c_rot = 2.0 * zeta * math.sqrt(k_rot * inertia_factor * J)
                terms.append(
                    Term(name, types, critical_step(k_rot, c_rot, 0.4 * J), SPRING_FRACTION)
                )
    return terms


def limiting(terms: list[Term]) -> Term:
    return min(terms, key=lambda t: t.safe)


# ----------------------------------------------------------------------------- running
@dataclass
class Outcome:
    row: Row
    multiple: float
    dt: float
    returncode: int
    stopped: bool  # the check stopped the run with an error
    message: str  # the check's setup line (or error)
    finite: bool
    e_rel_max: float = math.nan  # max over t of E(t)/E0 - 1
    e_rel_end: float = math.nan  # E(end)/E0 - 1
    output: str = field(default="", repr=False)


def contact_duration(row: Row) -> float:
    m1 = sphere_mass(row.r1)
    meff = m1 if row.wall else m1 * sphere_mass(row.r2) / (m1 + sphere_mass(row.r2))
    zeta = damping_ratio(row.e)
    return math.pi / (math.sqrt(row.kn / meff) * math.sqrt(1.0 - zeta**2))


def _scene_variables(
    row: Row, dt: float, nsteps: int, check: str, grav: bool, gap: float
) -> dict[str, object]:
    """The variables of contact.in for `row`: the spheres start `gap` apart (surface to
    surface), approaching."""
    if row.wall:
        x1, x2, y2 = row.r1 + gap, 0.0, 0.0
    else:
        # centre distance r1 + r2 + gap along a line at impact parameter b to the x axis
        b = 0.5 * (row.r1 + row.r2) if row.oblique else 0.0
        dx = math.sqrt((row.r1 + row.r2 + gap) ** 2 - b * b)
        x1, x2, y2 = -0.5 * dx, 0.5 * dx, b
    return {
        "r1": row.r1,
        "r2": row.r2,
        "rho": RHO,
        "kn": row.kn,
        "e": row.e,
        "mus": row.mus,
        "mur": row.mur,
        "kt_ratio": row.kt_ratio,
        "wall": int(row.wall),
        "x1": x1,
        "x2": x2,
        "y2": y2,
        "v0": row.v0,
        "dt": dt,
        "nsteps": nsteps,
        "every": max(1, nsteps // 2000),
        "check": check,
        "bridge": int(row.bridge),
        "grav": int(grav),
        "scenedir": str(HERE),
        "mu": row.mu,
        "dmin": row.dmin,
        "theta_deg": row.theta_deg,
        "gamma": GAMMA,
        "content": CONTENT,
        "w0": row.w0,
    }


def _read_energy(oc: Outcome, efile: Path, row: Row, grav: bool) -> None:
    """Finiteness and the largest and final relative energy change (kinetic + normal spring
    energy against the initial kinetic energy; not with gravity) of energy.txt into `oc`."""
    if not (efile.exists() and efile.stat().st_size > 0):
        return
    data = np.loadtxt(efile, ndmin=2)
    oc.finite = oc.finite and bool(np.all(np.isfinite(data)))
    ke = data[:, 1] + data[:, 2]
    ov = np.clip(data[:, 3], 0.0, None)
    energy = ke + 0.5 * row.kn * ov**2
    e0 = ke[0] if not grav else np.nan
    if np.isfinite(e0) and e0 > 0.0:
        oc.e_rel_max = float(np.max(energy) / e0 - 1.0)
        oc.e_rel_end = float(energy[-1] / e0 - 1.0)


def run_row(
    row: Row,
    multiple: float,
    workdir: Path,
    check: str = "warn no",
    dt: float | None = None,
    nsteps: int | None = None,
    grav: bool = False,
    gap: float | None = None,
) -> Outcome:
    """Run contact.in for `row` at dt = multiple * (predicted largest safe dt) unless dt is
    given."""
    lim = limiting(predicted_terms(row))
    if dt is None:
        dt = multiple * lim.safe
    v_rel = row.v0 if row.wall else 2.0 * row.v0
    if gap is None:
        gap = v_rel * 5.0 * dt  # contact after ~5 steps
    if nsteps is None:
        t_end = gap / v_rel + 4.0 * contact_duration(row)
        nsteps = int(math.ceil(t_end / dt)) + 10
    variables = _scene_variables(row, dt, nsteps, check, grav, gap)
    exe = liggghts_bin()
    if not exe.exists():
        raise FileNotFoundError(f"LIGGGHTS binary {exe} not found: build it or set LIGGGHTS_BIN")
    cmd = [str(exe), "-in", str(HERE / "contact.in"), "-log", "none", "-echo", "none"]
    for k, v in variables.items():
        cmd += ["-var", k, repr(v) if isinstance(v, float) else str(v)]
    workdir.mkdir(parents=True, exist_ok=True)
    proc = subprocess.run(
        cmd, cwd=workdir, capture_output=True, text=True, errors="replace", timeout=300
    )
    out = proc.stdout + proc.stderr
    check_lines = ("check/timestep/lsd", "ERROR: check/timestep/lsd")
    line = next((ln for ln in out.splitlines() if ln.startswith(check_lines)), "")
    stopped = "ERROR: check/timestep/lsd" in out
    oc = Outcome(
        row, multiple, dt, proc.returncode, stopped, line, "nan" not in out.lower(), output=out
    )
    _read_energy(oc, workdir / "energy.txt", row, grav)
    return oc


# ----------------------------------------------------------------------------- the matrix
BASE = Row("base", "base: 2 x 1 mm, k_n 1e3 N/m, e 0.95, head-on")
DRY_ROWS = [
    BASE,
    replace(BASE, label="kn=1", factor="k_n = 1 N/m", kn=1.0),
    replace(BASE, label="kn=1e6", factor="k_n = 1e6 N/m", kn=1e6),
    replace(BASE, label="ratio=2", factor="radius ratio 2", ratio=2.0),
    replace(BASE, label="ratio=10", factor="radius ratio 10", ratio=10.0),
    replace(BASE, label="e=0.1", factor="e = 0.1", e=0.1),
    replace(BASE, label="e=1", factor="e = 1 (elastic)", e=1.0),
    replace(BASE, label="wall", factor="sphere on plane wall", wall=True),
    replace(BASE, label="oblique", factor="oblique impact, mu_r = 0.1", oblique=True, mur=0.1),
    replace(
        BASE, label="stiff k_t", factor="oblique impact, k_t = 10 k_n", oblique=True, kt_ratio=10.0
    ),
    replace(BASE, label="mu_r=1", factor="oblique impact, mu_r = mu_tw = 1", oblique=True, mur=1.0),
]
WET_BASE = replace(BASE, label="wet", factor="wet: mu 0.1 Pa s, d_min 10 um, theta 0", bridge=True)
WET_ROWS = [
    WET_BASE,
    replace(WET_BASE, label="wet mu=0", factor="wet, mu = 0", mu=0.0),
    replace(WET_BASE, label="wet mu=10", factor="wet, mu = 10 Pa s", mu=10.0),
    replace(WET_BASE, label="wet dmin=1um", factor="wet, d_min = 1 um", dmin=1e-6),
    replace(WET_BASE, label="wet theta=80", factor="wet, theta = 80 deg", theta_deg=80.0),
    replace(WET_BASE, label="wet wall", factor="wet, sphere on plane wall", wall=True),
]


def rows() -> list[Row]:
    return DRY_ROWS + WET_ROWS


def outcome_text(oc: Outcome) -> str:
    if oc.stopped:
        return "stopped by the check at setup"
    if oc.returncode != 0:
        return f"LIGGGHTS failed (exit {oc.returncode})"
    if not oc.finite:
        return "NaN"
    return f"finite, E_max/E0 - 1 = {oc.e_rel_max:+.2%}, E_end/E0 - 1 = {oc.e_rel_end:+.2%}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = ap.parse_args()
    from tqdm import tqdm

    out = []
    with tempfile.TemporaryDirectory() as tmp:
        todo = [(r, mult) for r in rows() for mult in (0.5, 2.0)]
        for k, (row, mult) in enumerate(tqdm(todo, desc="matrix")):
            out.append(run_row(row, mult, Path(tmp) / f"run{k}"))
    if args.markdown:
        print("| case | limiting element (predicted) | largest safe dt [s] | dt | outcome |")
        print("|---|---|---|---|---|")
    for oc in out:
        lim = limiting(predicted_terms(oc.row))
        if args.markdown:
            print(
                f"| {oc.row.factor} | {lim.name}, {lim.types} | {lim.safe:.3g} | "
                f"{oc.multiple:g}x = {oc.dt:.3g} s | {outcome_text(oc)} |"
            )
        else:
            print(
                f"{oc.row.label:14s} {oc.multiple:4.1f}x dt={oc.dt:.3g}  {outcome_text(oc)}\n"
                f"    {oc.message}"
            )


if __name__ == "__main__":
    main()
