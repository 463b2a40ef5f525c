"""Reading runs honestly: the drum radius of a run without its log, frames that do not belong to
the run, resumed runs (appended log segments), runs killed while writing (text and gzip),
gzip and mixed folders."""

from __future__ import annotations

import gzip
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest
from drumpost_testdata import bed_points, mix_fraction, write_particles

from drumpost.cli import main
from drumpost.dumpio import iter_text_frames
from drumpost.errors import TruncatedFrameWarning
from drumpost.runinfo import TimeAxis, parse_log

DATA = Path(__file__).parent / "data" / "drumpost_wet_test"


def small_run(root: Path, steps, radius: float = 0.02, n: int = 400, seed: int = 1) -> Path:
    """Particle dumps of a bed in a drum of ``radius`` at the given steps (no log)."""
    rng = np.random.default_rng(seed)
    root.mkdir(parents=True, exist_ok=True)
    pos = bed_points(n, rng, radius=radius, margin=0.0021)
    r, t = mix_fraction(pos, 0.5, rng)
    for s in steps:
        write_particles(root / f"particles_{s}.dump", [(s, pos, r, t)])
    return root


def log_text(dt: float, every: int, n_rot: int = 0) -> str:
    text = f"timestep {dt}\ndump dpart all custom {every} runs/x/particles_*.dump id type\n"
    if n_rot:
        text = f"drum: new run in runs/x (run.params written), {n_rot} rotation steps\n" + text
    return text


def snapshot(folder: Path):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


# ----------------------------------------------------------------------------- drum radius
def test_radius_of_a_run_without_log_is_inferred_from_the_particles_and_said(tmp_path, capsys):
    # the real 40 mm test-preset fill, without its log: not the paper's 500 mm drum
    run = tmp_path / "r"
    run.mkdir()
    shutil.copy(DATA / "particles_0.dump.gz", run / "particles_0.dump.gz")
    out = tmp_path / "rep"
    assert main(["report", str(run), "-o", str(out), "--cell", "auto", "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert "drum radius not in a log or run.params: inferred" in err and "--radius" in err
    inferred = float(err.split("inferred ")[1].split(" mm")[0])
    assert abs(inferred - 20.0) <= 0.5  # the case prints D = 0.04 m; the bed touches the wall
    assert f"inner radius {inferred:.4g} mm (r, inferred from the particles)" in (
        (out / "summary.md").read_text()
    )


def test_radius_refused_naming_radius_when_nothing_tells(tmp_path, capsys):
    p = write_particles(tmp_path / "particles_0.dump", [(0, np.zeros((0, 3)), [], [])])
    csv = tmp_path / "S.csv"
    assert main(["segregation", str(p), "--csv", str(csv), "--quiet"]) == 2
    assert "give --radius M" in capsys.readouterr().err
    assert not csv.exists()


def test_run_params_diameter_is_used_without_a_log(tmp_path, capsys):
    run = small_run(tmp_path / "r", [0, 100, 200])
    (run / "run.params").write_text("case drum_dry\npreset test\nD 0.04\nn_out 100\n")
    out = tmp_path / "rep"
    assert main(["report", str(run), "-o", str(out), "--cell", "auto", "--no-progress"]) == 0
    assert "inferred" not in capsys.readouterr().err
    assert "inner radius 20 mm (r, run.params)" in (out / "summary.md").read_text()


# ----------------------------------------------------------------------------- schedule
def test_frame_of_another_run_is_refused_naming_file_and_schedule(tmp_path, capsys):
    run = small_run(tmp_path / "r", [0, 100, 200, 300])
    (run / "log.liggghts").write_text(log_text(4e-5, 100))
    small_run(run, [136])  # left over from a run with another dt and output interval
    csv = run / "S.csv"
    csv.write_text("kept\n")
    before = snapshot(run)
    assert (
        main(["segregation", str(run), "--csv", str(csv), "--force", "--quiet", "--cell", "auto"])
        == 2
    )
    err = capsys.readouterr().err
    assert "particles_136.dump: a frame at step 136 does not belong to this run" in err
    assert "every 100 steps from 0, dt = 4e-05 s (log)" in err
    assert snapshot(run) == before
    out = tmp_path / "rep"
    assert main(["report", str(run), "-o", str(out), "--no-progress", "--cell", "auto"]) == 2
    assert "particles_136.dump" in capsys.readouterr().err and not out.exists()


def test_frame_beyond_the_rotation_and_disagreeing_run_params_are_refused(tmp_path, capsys):
    run = small_run(tmp_path / "r", [0, 100, 200, 300])
    (run / "log.liggghts").write_text(log_text(4e-5, 100, n_rot=200) + "drum: D = 0.04 m\n")
    assert main(["segregation", str(run), "--quiet"]) == 2
    assert "step 300 does not belong" in capsys.readouterr().err
    (run / "particles_300.dump").unlink()
    assert main(["segregation", str(run), "--quiet"]) == 0
    (run / "run.params").write_text("dt 5e-05\nn_out 100\n")
    assert main(["segregation", str(run), "--quiet"]) == 2
    assert "dt = 5e-05 s but the log" in capsys.readouterr().err
    (run / "run.params").write_text("dt 4e-05\nn_out 50\n")
    assert main(["segregation", str(run), "--quiet"]) == 2
    assert "n_out = 50 but the log's dump dpart writes every 100 steps" in (capsys.readouterr().err)


def test_real_run_is_on_its_log_schedule(tmp_path):
    # the fixture's log: dump dpart ... custom 2815; frames at 0 and 8445 = 3 x 2815
    run = tmp_path / "r"
    shutil.copytree(DATA, run)
    csv = tmp_path / "S.csv"
    assert main(["segregation", str(run), "--csv", str(csv), "--quiet"]) == 0
    assert [ln.split(",")[0] for ln in csv.read_text().splitlines()[1:]] == ["0", "8445"]


# ----------------------------------------------------------------------------- resumed runs
THERMO_HEAD = "    Step           Time           revs\n"


def thermo(rows) -> str:
    return THERMO_HEAD + "".join(f"{s} {t} {r}\n" for s, t, r in rows)


def test_resumed_log_reads_as_one_series_later_segment_wins(tmp_path):
    # segment 1 runs 0..300 and is killed (last row cut); segment 2 resumes at step 200 from a
    # checkpoint and repeats 200..300 with its own values, then continues to 400 (a progress
    # line of fix print between its thermo rows)
    log = tmp_path / "log.liggghts"
    log.write_text(
        "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\ntimestep 0.001\n"
        + thermo([(0, 0.0, 0.0), (100, 0.1, 0.01)])
        + "Loop time of 1 on 1 procs\n"
        + thermo([(100, 0.1, 0.01), (200, 0.2, 0.02), (300, 9.9, 9.9)])
        + "400 0.4"  # killed while writing
        + "\ndrum: resumed at step 200 of 400 from runs/x/checkpoint.0.restart\n"
        + "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)\ntimestep 0.001\n"
        + thermo([(200, 0.2, 0.02), (300, 0.3, 0.03)])
        + "drum: progress 80.0 % (0.03 of 0.04 rev, step 320), 203 steps/s, ETA 0 h\n"
        + "400 0.4 0.04\nLoop time of 2 on 1 procs\n"
    )
    info = parse_log(log)
    np.testing.assert_array_equal(info.thermo["Step"], [0, 100, 200, 300, 400])
    np.testing.assert_allclose(info.thermo["revs"], [0, 0.01, 0.02, 0.03, 0.04])
    assert info.resumed_at == [200] and info.n_rot == 400
    ta = TimeAxis.build(None, None, 0, info)
    assert ta.revolutions(350, ta.time(350)) == pytest.approx(0.035)


def test_multi_frame_dump_with_a_resumed_segment_keeps_the_later_frame(tmp_path, capsys):
    rng = np.random.default_rng(3)
    pos = bed_points(300, rng, radius=0.02, margin=0.0021)
    r, t = mix_fraction(pos, 0.5, rng)
    sep = np.where(pos[:, 0] > 0, 0.002, 0.001)
    p = tmp_path / "particles.dump"
    # first segment: 0, 100 (mixed); the resumed segment appends 100 again (separated), 200
    write_particles(p, [(0, pos, r, t), (100, pos, r, t)])
    write_particles(tmp_path / "seg2.dump", [(100, pos, sep, t), (200, pos, r, t)])
    with open(p, "a") as fh:
        fh.write((tmp_path / "seg2.dump").read_text())
    csv = tmp_path / "S.csv"
    assert main(["segregation", str(p), "--csv", str(csv), "--radius", "0.02", "--quiet"]) == 0
    rows = [ln.split(",") for ln in csv.read_text().splitlines()[1:]]
    assert [r[0] for r in rows] == ["0", "100", "200"]
    # a fully separated frame (by construction: the species split at x = 0) has S = sqrt(a(1-a))
    large = sep > 0.0015
    a = 8 * large.sum() / (8 * large.sum() + (~large).sum())
    assert float(rows[1][3]) == pytest.approx(np.sqrt(a * (1 - a)), abs=1e-12)


# ----------------------------------------------------------------------------- killed runs
def _frames(n=5, m=2000):
    rng = np.random.default_rng(0)
    return [
        {
            "step": k * 10,
            "columns": ["id", "x"],
            "data": np.column_stack([np.arange(m), rng.random(m)]),
        }
        for k in range(n)
    ]


@pytest.mark.parametrize("cut", ["mid-frame", "trailer"])
def test_gzip_dump_cut_short_gives_the_frames_before_with_a_warning(tmp_path, cut):
    from drumpost.writers import write_text_dump

    full = write_text_dump(tmp_path / "full.dump.gz", _frames())
    raw = full.read_bytes()
    p = tmp_path / "particles.dump.gz"
    p.write_bytes(raw[: len(raw) * 7 // 10] if cut == "mid-frame" else raw[:-6])
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        steps = [f.step for f in iter_text_frames(p)]
    assert len(w) == 1 and issubclass(w[0].category, TruncatedFrameWarning)
    assert str(p) in str(w[0].message)
    if cut == "trailer":  # only the gzip end marker is missing: every frame is complete
        assert steps == [0, 10, 20, 30, 40] and "after the last complete frame" in str(w[0].message)
    else:
        assert 1 <= len(steps) < 5 and steps == [10 * k for k in range(len(steps))]


def test_report_of_a_gzip_run_with_gzip_pairs_and_a_mixed_folder_refused(tmp_path, capsys):
    from test_drumpost_cli import make_run

    run = make_run(tmp_path / "r", 4, 0.7, 2)
    for f in list(run.glob("*.dump")):
        with open(f, "rb") as src, gzip.open(f.with_suffix(".dump.gz"), "wb") as dst:
            dst.write(src.read())
        f.unlink()
    out = tmp_path / "rep"
    assert main(["report", str(run), "-o", str(out), "--no-progress", "--radius", "0.25"]) == 0
    assert (out / "force_stats.csv").is_file()
    small_run(run, [40000], radius=0.25)  # a plain dump among the gzip ones
    out2 = tmp_path / "rep2"
    assert main(["report", str(run), "-o", str(out2), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "holds both gzip and plain particles dumps" in err and not out2.exists()
