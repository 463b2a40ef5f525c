"""Errors that must neither vanish nor mislead: unwritable outputs, cell sizes out of range,
failed and forced reports, NaN positions, and hints that are true for the command printing
them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from drumpost_testdata import bed_points, mix_fraction, separated_bed, write_particles
from test_drumpost_cli import make_run

from drumpost.cli import main
from drumpost.errors import OptionError
from drumpost.geometry import DrumGeometry
from drumpost.particles import ParticleFrame
from drumpost.pattern import classify_pattern
from drumpost.segregation import cell_stats


def small_bed(path: Path, n: int = 500, radius: float = 0.02, seed: int = 2) -> Path:
    rng = np.random.default_rng(seed)
    pos = bed_points(n, rng, radius=radius, margin=0.0021)
    r, t = mix_fraction(pos, 0.5, rng)
    return write_particles(path, [(0, pos, r, t)])


def one_line_error(err: str, command: str) -> str:
    lines = [ln for ln in err.splitlines() if "error:" in ln]
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith(f"drumpost {command}: error: ")
    return lines[0]


def test_unwritable_outputs_give_one_line_errors(tmp_path, capsys):
    p = small_bed(tmp_path / "particles_0.dump")
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder\n")
    assert (
        main(
            ["segregation", str(p), "--radius", "0.02", "--csv", str(blocker / "S.csv"), "--quiet"]
        )
        == 2
    )
    assert "a_file" in one_line_error(capsys.readouterr().err, "segregation")
    run = make_run(tmp_path / "r", 3, 0.5, 1, pairs=False)
    assert main(["report", str(run), "-o", str(blocker / "rep"), "--no-progress"]) == 2
    assert "cannot write" in one_line_error(capsys.readouterr().err, "report")
    assert blocker.read_text() == "not a folder\n"


@pytest.mark.parametrize("cell", ["1e-9", "8", "0.05"])
def test_cell_outside_a_quarter_small_diameter_to_the_radius_is_refused(tmp_path, capsys, cell):
    p = small_bed(tmp_path / "particles_0.dump")
    csv = tmp_path / "S.csv"
    assert (
        main(
            [
                "segregation",
                str(p),
                "--radius",
                "0.02",
                "--cell",
                cell,
                "--csv",
                str(csv),
                "--quiet",
            ]
        )
        == 2
    )
    line = one_line_error(capsys.readouterr().err, "segregation")
    # small particles of 2 mm: the range is 0.5 mm to the 20 mm radius
    assert f"--cell {float(cell):g} m is outside the allowed range 0.0005 m" in line
    assert "to 0.02 m (the drum radius)" in line and not csv.exists()


def test_a_grid_too_fine_for_memory_is_refused_before_allocating():
    xz = np.array([[0.0, 0.0], [0.5, 0.5]])
    with pytest.raises(OptionError, match=r"grid of about 5e\+08 x 5e\+08 cells"):
        cell_stats(xz, np.ones(2), np.array([True, False]), cell=1e-9)


def test_failed_report_leaves_nothing_and_force_replaces_the_whole_folder(tmp_path, capsys):
    run = make_run(tmp_path / "runs" / "dry", 6, 0.6, 3)
    out = tmp_path / "rep"
    assert main(["report", str(run), "-o", str(out), "--labels", "first", "--no-progress"]) == 0
    (out / "notes.txt").write_text("written after the report\n")
    assert (out / "segregation_first.csv").is_file()
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    # a failing rerun (cell out of range) changes nothing
    assert (
        main(["report", str(run), "-o", str(out), "--force", "--cell", "9", "--no-progress"]) == 2
    )
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert [p.name for p in out.parent.iterdir() if p.name.startswith(".rep")] == []
    assert (
        main(["report", str(run), "-o", str(out), "--force", "--labels", "second", "--no-progress"])
        == 0
    )
    names = {p.name for p in out.iterdir()}
    assert "segregation_second.csv" in names
    assert "segregation_first.csv" not in names and "notes.txt" not in names
    # --force replaces a report folder only
    other = tmp_path / "mine"
    other.mkdir()
    (other / "thesis.tex").write_text("x")
    assert main(["report", str(run), "-o", str(other), "--force", "--no-progress"]) == 2
    assert "holds no summary.md" in capsys.readouterr().err
    assert [p.name for p in other.iterdir()] == ["thesis.tex"]


def test_nan_positions_name_file_step_and_particle(tmp_path, capsys):
    rng = np.random.default_rng(4)
    pos, radius, types = separated_bed(50, 400, rng)
    bad = pos.copy()
    bad[17, 2] = np.nan
    p = write_particles(
        tmp_path / "particles.dump", [(0, pos, radius, types), (500, bad, radius, types)]
    )
    assert main(["segregation", str(p), "--radius", "0.25", "--quiet"]) == 2
    line = one_line_error(capsys.readouterr().err, "segregation")
    # frame 2 starts at line 460 (9 header lines + 450 particles + 1); particle 18 is 9 + 18 on
    assert f"{p}:{460 + 9 + 17}:" in line
    assert "1 of 450 particles have NaN or infinite positions in the frame at step 500" in line
    assert "particle id 18" in line


def test_hints_are_options_of_the_command_that_prints_them(tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["segregation", str(empty), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "--particles" not in err and "give the particle dump files as arguments" in err
    assert main(["report", str(empty), "-o", str(tmp_path / "rep")]) == 2
    assert "pass --particles GLOB" in capsys.readouterr().err
    # a 40 mm drum with --cell auto: the coarse-cell note does not advise --cell auto
    run = make_run(tmp_path / "r40", 3, 0.5, 5, pairs=False)
    for f in run.glob("particles_*.dump"):
        f.unlink()
    for k in range(3):
        small_bed(run / f"particles_{k * 10000}.dump", seed=k)
    out = tmp_path / "rep40"
    assert (
        main(
            [
                "report",
                str(run),
                "-o",
                str(out),
                "--cell",
                "auto",
                "--radius",
                "0.02",
                "--no-progress",
            ]
        )
        == 0
    )
    md = (out / "summary.md").read_text()
    assert "segregation cells across the drum" in md and "consider --cell auto" not in md
    out2 = tmp_path / "rep40b"
    assert (
        main(
            [
                "report",
                str(run),
                "-o",
                str(out2),
                "--cell",
                "0.02",
                "--radius",
                "0.02",
                "--no-progress",
            ]
        )
        == 0
    )
    assert "--cell auto gives 8 mm cells here" in (out2 / "summary.md").read_text()


def test_sparse_pattern_hint_matches_the_bins_left():
    rng = np.random.default_rng(6)
    pos = bed_points(60, rng, radius=0.02, margin=0.0021)
    fr = ParticleFrame(step=0, pos=pos, radius=np.where(rng.random(60) < 0.5, 0.002, 0.001))
    with pytest.raises(OptionError) as ei:
        classify_pattern(fr, geometry=DrumGeometry(radius=0.02))
    assert "the fewest for modes up to 12" in str(ei.value)
    assert "smaller --m-max" in str(ei.value) and "fewer angular bins (n_theta)" not in str(
        ei.value
    )
    with pytest.raises(OptionError) as ei:
        classify_pattern(fr, geometry=DrumGeometry(radius=0.02), n_theta=36)
    assert "allows down to 2 x --m-max + 1 = 25" in str(ei.value)


def test_default_cell_too_large_for_a_small_drum_says_it_is_the_default(tmp_path, capsys):
    p = small_bed(tmp_path / "particles_0.dump")
    assert main(["segregation", str(p), "--radius", "0.015", "--quiet"]) == 2
    line = one_line_error(capsys.readouterr().err, "segregation")
    assert "the default --cell 0.02 m (the paper's cell, for its 500 mm drum)" in line
    assert "give --cell auto" in line
