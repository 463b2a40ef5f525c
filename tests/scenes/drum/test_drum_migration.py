"""The wet drum case with liquid migration (-var liquid_migration 1, docs/liquid-bridge.md
"Liquid migration") on the `test` preset: the liquid budget line of every thermo output is
constant to 1e-12 relative while no particle is inserted, equal to c * sum(4/3 pi r^3) over the
particles of the dump (the films set at insertion: nothing lost or made), on 2 ranks; liquid does
sit in bridges; a run cut back to a rotation checkpoint and resumed prints the same budget and
writes the same dumps."""

from __future__ import annotations

import csv
import math
import re
import shutil
from pathlib import Path

import drum_outputs as do
import pytest
import test_drum_resume as tr

CONTENT = 0.03  # cases/drum_common.in liquid_content
_LINE = re.compile(
    r"^drum: liquid budget step (\S+) atoms (\S+) films (\S+) bridges (\S+) total (\S+)$", re.M
)


def budget(text: str) -> list[tuple[int, int, float, float, float]]:
    return [
        (int(float(a)), int(float(b)), float(c), float(d), float(e))
        for a, b, c, d, e in _LINE.findall(text)
    ]


def liquid_at_insertion(rundir: Path) -> float:
    r = do.read_dump(rundir / "particles_0.dump").col("radius")
    return CONTENT * sum(4.0 / 3.0 * math.pi * x**3 for x in r)


@pytest.fixture(scope="module")
def migration_run(tmp_path_factory) -> tuple[Path, str]:
    work = tmp_path_factory.mktemp("drum_wet_migration")
    rundir, out = do.run_case(
        "drum_wet",
        do.PRESET,
        work,
        2,
        "lsd",
        "primitive",
        extra=("-var", "liquid_migration", "1", "-var", "dump_liquid", "1"),
    )
    return rundir, out


def test_budget_constant_and_equal_to_the_inserted_liquid(migration_run):
    rundir, out = migration_run
    rows = budget((rundir / "log.liggghts").read_text())
    assert len(rows) >= 10, out[-2000:]
    natoms = do.read_dump(rundir / "particles_0.dump").data.shape[0]
    rows = [r for r in rows if r[1] == natoms]
    assert len(rows) >= 10
    expected = liquid_at_insertion(rundir)
    for step, _, films, bridges, total in rows:
        assert total == pytest.approx(expected, rel=1e-12, abs=0.0), step
        assert films >= 0.0 and bridges >= 0.0
    assert max(r[3] for r in rows) > 0.1 * expected, "no liquid in bridges: nothing migrated"


def test_drumpost_liquid_finds_the_whole_liquid_in_the_last_frame(migration_run, tmp_path):
    # drumpost liquid reads the dumped films and bridge shares: over the whole bed they hold the
    # liquid set at insertion, c of the particles' volume (to the dump's 6 digits), part of it in
    # bridges
    from drumpost._cli import main

    rundir, _ = migration_run
    out = tmp_path / "liquid.csv"
    assert main(["liquid", str(rundir), "--csv", str(out), "--no-progress"]) == 0
    rows = {(r["species"], r["ring"]): r for r in csv.DictReader(out.open())}
    assert float(rows["both", "all"]["held_content"]) == pytest.approx(CONTENT, rel=2e-5)
    assert float(rows["small", "all"]["share"]) + float(rows["large", "all"]["share"]) == (
        pytest.approx(1.0, rel=1e-12)
    )
    assert float(rows["both", "all"]["film_content"]) < CONTENT  # some liquid is in bridges


def test_mesh_walls_keep_the_budget(tmp_path):
    """The drum STL as walls (one rank, 0.2 revolution, 3.4 s: long enough for particles to pass
    between triangles while bridged to the wall): LIGGGHTS drops a wall bridge's history when the
    particle passes to a triangle that is not coplanar and copies it to a coplanar neighbour
    triangle; the particle's ledger settles both (docs/liquid-bridge.md "Liquid migration"), the
    budget stays."""
    rundir, _ = do.run_case(
        "drum_wet",
        do.PRESET,
        tmp_path,
        1,
        "lsd",
        "mesh",
        extra=("-var", "liquid_migration", "1", "-var", "revolutions", "0.2")
        + ("-var", "out_every_rev", "0.01", "-var", "checkpoint_every_rev", "0.2"),
    )
    rows = budget((rundir / "log.liggghts").read_text())
    assert len(rows) >= 20
    expected = liquid_at_insertion(rundir)
    for step, _, _, _, total in rows:
        assert total == pytest.approx(expected, rel=1e-12, abs=0.0), step


def test_resume_prints_the_same_budget(tmp_path):
    """One rank: the uninterrupted run, then the same run cut back to its first rotation
    checkpoint and resumed: the same budget lines after the resume point, the same dumps."""
    mig = ("-var", "liquid_migration", "1")
    src = tmp_path / "a"
    tr._ok(tr._cmd("drum_wet", src, *mig), tmp_path / "wa")
    steps = tr._checkpoints(src)
    rundir = tmp_path / "b"
    tr._cut_back(src, rundir, steps[1], truncate_newest=False)
    text = tr._ok(tr._cmd("drum_wet", rundir, *mig, "-var", "resume", "1"), tmp_path / "wb")
    assert re.search(r"^drum: resumed at step", text, re.M)
    # the fill and settle phase counts its own steps from 0: the rotation's lines are the last
    full = {r[0]: r for r in budget((src / "log.liggghts").read_text())}
    resumed = {r[0]: r for r in budget(text) if r[0] > steps[1]}
    assert resumed and all(resumed[s] == full[s] for s in resumed)
    out_a, out_b = tr._outputs(src), tr._outputs(rundir)
    assert sorted(out_a) == sorted(out_b)
    assert [n for n in out_a if out_a[n] != out_b[n]] == []
    shutil.rmtree(src, ignore_errors=True)


def test_fast_loop_and_generic_loop_move_the_same_liquid(tmp_path):
    """The pack's contact loop and LIGGGHTS' generic loop (-var fast_loop 0) call the
    same bookkeeping: byte-identical dumps and budget lines with migration on (one rank)."""
    runs = {}
    for fast in ("1", "0"):
        rundir = tmp_path / f"fast{fast}"
        text = tr._ok(
            tr._cmd("drum_wet", rundir, "-var", "liquid_migration", "1", "-var", "fast_loop", fast),
            tmp_path / f"w{fast}",
        )
        runs[fast] = (tr._outputs(rundir), budget(text))
    assert runs["1"][1] and runs["1"][1] == runs["0"][1]
    assert runs["1"][0] == runs["0"][0]


def test_migration_needs_the_wet_lsd_case(tmp_path):
    # stock wet needs mesh walls (its own refusal otherwise)
    for case, model, walls, message in [
        ("drum_dry", "lsd", "primitive", "liquid_migration = 1 needs the wet case"),
        ("drum_wet", "stock", "mesh", "liquid_migration = 1 needs model lsd"),
    ]:
        rc, text = tr._run(
            tr._cmd(
                case,
                tmp_path / case / "run",
                "-var",
                "liquid_migration",
                "1",
                "-var",
                "model",
                model,
                "-var",
                "walls",
                walls,
            ),
            tmp_path / case,
        )
        assert rc != 0
        assert any(message in ln for ln in tr._error_lines(text)), text[-1500:]
