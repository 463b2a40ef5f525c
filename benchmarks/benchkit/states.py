"""Benchmark start states, made once and cached: every timed run starts from the same file.

* bed   dense bidisperse bed (2 + 4 mm, 8:1 in number = equal solid volumes), periodic in x, y,
        poured and settled by benchmarks/scenes/bed_make.in (write_data).
* demo  the demo drum of the cases, filled and settled by the real case
        (cases/drum_dry.in -var preset demo -var revolutions 0), whose particle dump at the start
        of rotation is turned into a data file.
* full  the paper's full drum (0.5 m x 15 mm, 92,847 small + 11,606 large, small left, large
        right as in the paper's Fig. 3): the case's own insertion + settling would take ~1 h of
        this machine, so the beads are placed on close-packed hexagonal layers (x-z planes, stacked along the axis)
        filling each half of the drum from the bottom (packing ~0.59 for both sizes) and relaxed under gravity
        with the case's models (benchmarks/scenes/drum_run.in relax N).
"""
from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np

from .liggghts import REPO, SCENES, run_scene

DRUM_THICKNESS = 0.015
SEED_N_SMALL, SEED_N_LARGE = 92847, 11606


def bed_state(cache: Path, n_large: int, t_settle: float) -> Path:
    state = cache / f"bed_L{n_large}_t{t_settle:g}.data"
    if not state.exists():
        tmp = state.with_suffix(".tmp")
        run_scene(SCENES / "bed_make.in", {"state": tmp, "N_large": n_large, "t_settle": t_settle},
                  cache / f"make_{state.stem}", parse=False)
        tmp.rename(state)
    return state


def drum_mesh(cache: Path, diameter: float) -> Path:
    """STL of the drum as the cases name it; the repository's copy when it exists."""
    name = f"drum_D{round(1000 * diameter)}_L{round(1000 * DRUM_THICKNESS)}.stl"
    shipped = REPO / "meshes" / name
    if shipped.exists():
        return shipped
    out = cache / "meshes" / name
    if not out.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run([sys.executable, str(REPO / "meshes" / "make_drum_mesh.py"),
                        "--diameter", str(diameter), "--thickness", str(DRUM_THICKNESS),
                        "-o", str(out)], check=True, capture_output=True)
    return out


def preset_values(preset: str = "demo") -> dict[str, float]:
    """D [m] and steps_per_tc of a case preset (cases/include/preset_<name>.in), defaults of
    cases/drum_common.in where the preset does not set them."""
    import re
    text = (REPO / "cases" / "include" / f"preset_{preset}.in").read_text()
    vals = {"D": 0.5, "steps_per_tc": 20.0}
    for name in vals:
        m = re.search(rf"^variable\s+{name}\s+index\s+([0-9.eE+-]+)", text, re.M)
        if m:
            vals[name] = float(m.group(1))
    return vals


def demo_state(cache: Path, preset: str = "demo") -> Path:
    diameter = preset_values(preset)["D"]
    state = cache / f"drum_{preset}_D{round(1000 * diameter)}.data"
    if state.exists():
        return state
    mesh = drum_mesh(cache, diameter)
    rundir = cache / f"case_{preset}"
    run_scene(REPO / "cases" / "drum_dry.in",
              {"preset": preset, "revolutions": 0, "rundir": rundir, "meshdir": mesh.parent,
               "overwrite": 1},  # a folder left by an earlier attempt is replaced
              cache / f"make_{preset}", parse=False)
    dump = rundir / "particles_0.dump"
    write_data_from_dump(dump, state)
    return state


def read_dump(path: Path) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """Box bounds (3 x 2) and the atom columns of a single-frame text dump."""
    lines = path.read_text().splitlines()
    i = lines.index("ITEM: NUMBER OF ATOMS")
    n = int(lines[i + 1])
    j = next(k for k, ln in enumerate(lines) if ln.startswith("ITEM: BOX BOUNDS"))
    box = np.array([[float(v) for v in lines[j + 1 + d].split()[:2]] for d in range(3)])
    k = next(k for k, ln in enumerate(lines) if ln.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    data = np.loadtxt(lines[k + 1:k + 1 + n], ndmin=2)
    return box, data, cols


def write_data(path: Path, box: np.ndarray, ids: np.ndarray, types: np.ndarray,
               radius: np.ndarray, x: np.ndarray, v: np.ndarray, density: float = 2500.0,
               ntypes: int = 3) -> None:
    """LAMMPS data file for atom_style granular (type 3 = walls, no atoms)."""
    n = len(ids)
    with open(path, "w") as f:
        f.write("benchmark state (benchmarks/benchkit/states.py)\n\n")
        f.write(f"{n} atoms\n{ntypes} atom types\n\n")
        for d, name in enumerate("xyz"):
            f.write(f"{box[d, 0]:.10e} {box[d, 1]:.10e} {name}lo {name}hi\n")
        f.write("\nAtoms\n\n")
        rows = np.column_stack([ids, types, 2 * radius, np.full(n, density), x])
        np.savetxt(f, rows, fmt=["%d", "%d", "%.10e", "%.6e", "%.10e", "%.10e", "%.10e"])
        f.write("\nVelocities\n\n")
        rows = np.column_stack([ids, v, np.zeros((n, 3))])
        np.savetxt(f, rows, fmt=["%d"] + ["%.8e"] * 6)


def write_data_from_dump(dump: Path, state: Path) -> None:
    box, data, cols = read_dump(dump)
    c = {name: i for i, name in enumerate(cols)}
    write_data(state, box, data[:, c["id"]].astype(int), data[:, c["type"]].astype(int),
               data[:, c["radius"]], data[:, [c["x"], c["y"], c["z"]]],
               data[:, [c["vx"], c["vy"], c["vz"]]])


def hex_fill(diameter: float, n: int, R: float, L: float, side: int, spacing: float,
             rng: np.random.Generator) -> np.ndarray:
    """n sphere centres filling the half drum x*side > 0 from the bottom: close-packed
    hexagonal layers in the x-z plane (nearest distance spacing*diameter), ABC-stacked along
    the drum axis y, as many layers as fit between the end plates."""
    r = 0.5 * diameter
    a = spacing * diameter
    h = a * math.sqrt(3.0) / 2.0                 # row spacing inside a layer
    dy = a * math.sqrt(2.0 / 3.0)                # layer spacing
    margin = 1.0e-4
    width = L - 2.0 * (r + margin)
    nlay = int(math.floor(width / dy)) + 1
    y0 = -0.5 * (nlay - 1) * dy
    ni = int(math.ceil(R / a)) + 2
    nj = int(math.ceil(R / h)) + 2
    ii, jj = np.meshgrid(np.arange(-ni, ni + 1), np.arange(-nj, nj + 1), indexing="ij")
    layers = []
    for k in range(nlay):
        sx, sz = (k % 3) * 0.5 * a, (k % 3) * h / 3.0
        x = ii * a + (jj % 2) * 0.5 * a + sx
        z = jj * h + sz
        layers.append(np.column_stack([x.ravel(), np.full(x.size, y0 + k * dy), z.ravel()]))
    pts = np.vstack(layers)
    keep = (side * pts[:, 0] >= r + margin) & (np.hypot(pts[:, 0], pts[:, 2]) <= R - r - margin)
    pts = pts[keep]
    pts = pts[np.lexsort((pts[:, 1], side * pts[:, 0], pts[:, 2]))]
    if len(pts) < n:
        raise ValueError(f"lattice holds only {len(pts)} of {n} beads of d = {diameter} m")
    pts = pts[:n]
    return pts + 0.01 * (a - diameter) * rng.standard_normal(pts.shape)


def full_state(cache: Path, relax_steps: int = 2000, n_small: int = SEED_N_SMALL,
               n_large: int = SEED_N_LARGE, diameter: float = 0.5, spacing: float = 1.01) -> Path:
    state = cache / f"drum_full_S{n_small}_L{n_large}_r{relax_steps}.data"
    if state.exists():
        return state
    R = 0.5 * diameter
    rng = np.random.default_rng(20111)
    xs = hex_fill(0.002, n_small, R, DRUM_THICKNESS, -1, spacing, rng)
    xl = hex_fill(0.004, n_large, R, DRUM_THICKNESS, +1, spacing, rng)
    x = np.vstack([xs, xl])
    n = len(x)
    types = np.r_[np.ones(n_small, int), np.full(n_large, 2)]
    radius = np.r_[np.full(n_small, 0.001), np.full(n_large, 0.002)]
    bx, by = 1.02 * R, 0.5 * DRUM_THICKNESS + 0.001
    box = np.array([[-bx, bx], [-by, by], [-bx, bx]])
    lattice = cache / f"{state.stem}_lattice.data"
    write_data(lattice, box, np.arange(1, n + 1), types, radius, x, np.zeros((n, 3)))
    tmp = state.with_suffix(".tmp")
    mesh = drum_mesh(cache, diameter)
    run_scene(SCENES / "drum_run.in",
              {"state": lattice, "D": diameter, "meshfile": mesh, "relax": relax_steps,
               "save": 1, "write_state": tmp}, cache / f"make_{state.stem}", np=2, parse=False)
    tmp.rename(state)
    lattice.unlink()
    return state
