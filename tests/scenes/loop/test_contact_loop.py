"""The pack's contact loop (fast_loop on, the default) against LIGGGHTS' generic loop (fast_loop
off) on the same input: several thousand random two-particle contacts, dry and wet, must give
bit-identical trajectories, contact histories, forces and torques.

The pack's loop keeps the order of every floating-point operation of LIGGGHTS' loop
(contact_models/liggghts/detail/lsd_contact_loop.h), so the reference is equality of the bytes,
which is stricter than any tolerance. The configurations are drawn from a fixed seed: radii
1-2 mm, overlaps up to 2 % of the smaller radius, gaps up to the bridge's rupture range,
relative velocities up to 0.05 m/s and spins up to 200 rad/s (sliding, rolling and twisting
springs mobilise within the run), some particles resting on a floor wall.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drumpost.runinfo import parse_log

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[2]
SCENE = HERE / "random_pairs.in"
N_PAIRS = 3000
N_WALL = 200
SPACING = 0.012  # m between pair centres: pairs never meet each other
DENSITY = 2500.0


def write_pairs(path: Path, types: int, seed: int = 20261222) -> int:
    """Data file of N_PAIRS isolated random pairs and N_WALL particles at the floor z = 0, of
    atom types drawn from 1..types."""
    rng = np.random.default_rng(seed)
    side = int(np.ceil(N_PAIRS ** (1 / 3)))
    grid = np.stack(np.meshgrid(*[np.arange(side)] * 3, indexing="ij"), -1).reshape(-1, 3)
    centres = (grid[:N_PAIRS] + 1.0) * SPACING + np.array([0.0, 0.0, 0.01])
    r1 = rng.uniform(1e-3, 2e-3, N_PAIRS)
    r2 = rng.uniform(1e-3, 2e-3, N_PAIRS)
    n = rng.normal(size=(N_PAIRS, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    # separation: 70 % overlapping (up to 2 % of the smaller radius), 30 % apart (up to 0.1 r)
    rmin = np.minimum(r1, r2)
    overlap = np.where(
        rng.random(N_PAIRS) < 0.7,
        rng.uniform(0.0, 0.02, N_PAIRS) * rmin,
        -rng.uniform(0.0, 0.1, N_PAIRS) * rmin,
    )
    dist = r1 + r2 - overlap
    x1 = centres - 0.5 * dist[:, None] * n
    x2 = centres + 0.5 * dist[:, None] * n
    rw = rng.uniform(1e-3, 2e-3, N_WALL)
    xw = np.column_stack(
        [
            rng.uniform(0.01, side * SPACING, N_WALL),
            rng.uniform(0.01, side * SPACING, N_WALL),
            rw * (1.0 - rng.uniform(-0.02, 0.02, N_WALL)),
        ]
    )
    x = np.vstack([x1, x2, xw])
    radius = np.concatenate([r1, r2, rw])
    count = len(radius)
    # pair velocities: a common drift, and a relative velocity with a normal part between
    # -0.02 m/s (approaching) and +0.005 m/s and a tangential part of up to 0.05 m/s
    v = rng.uniform(-0.05, 0.05, (count, 3))
    vrel = rng.uniform(-0.05, 0.05, (N_PAIRS, 3))
    vrel -= np.sum(vrel * n, axis=1)[:, None] * n
    vrel += rng.uniform(-0.02, 0.005, N_PAIRS)[:, None] * n
    v[N_PAIRS : 2 * N_PAIRS] = v[:N_PAIRS] - vrel
    omega = rng.uniform(-200.0, 200.0, (count, 3))
    ids = np.arange(1, count + 1)
    hi = (side + 1) * SPACING + 0.02
    with path.open("w") as f:
        f.write(f"random pairs, seed {seed}\n\n{count} atoms\n{types} atom types\n\n")
        f.write(f"0 {hi} xlo xhi\n0 {hi} ylo yhi\n0 {hi} zlo zhi\n\nAtoms\n\n")
        kind = rng.integers(1, types + 1, count)
        rows = np.column_stack([ids, kind, 2 * radius, np.full(count, DENSITY), x])
        np.savetxt(f, rows, fmt=["%d", "%d", "%.17g", "%.6g", "%.17g", "%.17g", "%.17g"])
        f.write("\nVelocities\n\n")
        np.savetxt(f, np.column_stack([ids, v, omega]), fmt=["%d"] + ["%.17g"] * 6)
    return count


@pytest.fixture(scope="module")
def pairs_states(tmp_path_factory: pytest.TempPathFactory) -> dict[int, Path]:
    """The random pairs of one material (1 atom type) and of two (2 types)."""
    out = {}
    for types in (1, 2):
        out[types] = tmp_path_factory.mktemp("pairs") / f"pairs{types}.data"
        write_pairs(out[types], types)
    return out


def _run(run_liggghts, state: Path, wet: int, fast: str, np_: int, types: int):
    return run_liggghts(
        SCENE,
        vars={
            "state": state,
            "wet": wet,
            "fast": fast,
            "types": types,
            "out": "final",
            "nsteps": 10,
        },
        np=np_,
        subdir=f"wet{wet}_{fast}_np{np_}_types{types}",
    )


def _dump_rows(path: Path) -> np.ndarray:
    lines = path.read_text().splitlines()
    start = lines.index(next(s for s in lines if s.startswith("ITEM: ATOMS"))) + 1
    return np.array([[float(v) for v in s.split()] for s in lines[start:]])


# newton on is not among the cases: LIGGGHTS 3.8.0 refuses it for pair styles with contact
# history ("Pair granular with shear history requires newton pair off")
@pytest.mark.parametrize(
    "types, path",
    [(1, "batched"), (2, "contact by contact")],
    ids=["one-material-batched", "two-materials-contact-by-contact"],
)
@pytest.mark.parametrize("np_", [1, 2], ids=["np1", "np2"])
@pytest.mark.parametrize("wet", [0, 1], ids=["dry", "wet"])
def test_random_pairs_fast_loop_is_bit_identical_to_generic_loop(
    run_liggghts, pairs_states, wet, np_, types, path
):
    """Both ways of the pack's loop: batched (one set of coefficients, dry) and contact by
    contact (coefficients per type pair; and every wet pass)."""
    fast = _run(run_liggghts, pairs_states[types], wet, "on", np_, types)
    generic = _run(run_liggghts, pairs_states[types], wet, "off", np_, types)
    path = "contact by contact (wet" if wet else path
    assert f"model lsd contact loop: the pack's own, {path}" in fast.output
    assert "model lsd wall contact: the pack's own" in fast.output
    assert "model lsd wall contact" not in generic.output
    assert (
        "model lsd contact loop: LIGGGHTS' generic loop for passes with fast_loop off"
        in generic.output
    )
    # the state was not trivial: hundreds of contacts carry force and torque at the end (of the
    # 2100 pairs that start overlapping, the softer, more dissipative second material has
    # parted more of them by then)
    rows = _dump_rows(fast.file("final.dump"))
    assert np.count_nonzero(np.abs(rows[:, 10:13]).sum(axis=1)) > 0.3 * N_PAIRS
    assert np.count_nonzero(np.abs(rows[:, 13:16]).sum(axis=1)) > 0.3 * N_PAIRS
    assert fast.file("final.dump").read_bytes() == generic.file("final.dump").read_bytes()
    assert fast.file("final.restart").read_bytes() == generic.file("final.restart").read_bytes()


def _outputs(folder: Path) -> dict[str, bytes]:
    """The particle and pair dumps and the restart files of a drum run folder, by name."""
    names = sorted(p.name for p in folder.iterdir() if p.suffix in (".dump", ".restart"))
    return {n: (folder / n).read_bytes() for n in names}


@pytest.mark.parametrize("np_", [1, 2], ids=["np1", "np2"])
@pytest.mark.parametrize("case", ["drum_dry", "drum_wet"])
def test_drum_test_preset_fast_loop_is_bit_identical_to_generic_loop(run_liggghts, case, np_):
    """The whole drum case (fill, settle, rotation, walls, bridges, checkpoints, pair dumps
    through compute pair/gran/local) gives the same bytes on both loops, on 1 and 2 ranks."""
    runs = {}
    for fast in (1, 0):
        run = run_liggghts(
            REPO / "cases" / f"{case}.in",
            vars={
                "preset": "test",
                "casedir": REPO / "cases",
                "fast_loop": fast,
                "rundir": "out",
            },
            np=np_,
            subdir=f"fast{fast}",
        )
        runs[fast] = _outputs(run.file("out"))
        way = "contact by contact (wet" if case == "drum_wet" else "batched"
        assert (f"model lsd contact loop: the pack's own, {way}" in run.output) == (fast == 1)
        assert ("model lsd wall contact: the pack's own" in run.output) == (fast == 1)
        # drumpost names the pair dumps' history from the log's echoed pair_style line; this
        # run echoes no command, so a pair model read from its log came from a log line of the
        # contact loop that reads as one (it would rename the wet dumps' bridge columns)
        assert parse_log(run.file("out") / "log.liggghts").pair_models == {}
    assert len(runs[1]) > 5 and any(n.startswith("pairs_") for n in runs[1])
    assert runs[1].keys() == runs[0].keys()
    differ = [n for n in runs[1] if runs[1][n] != runs[0][n]]
    assert not differ, f"fast and generic loop differ in {differ}"
