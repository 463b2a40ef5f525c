"""Command line: CSV columns, time/revolution columns, no overwrite without --force, --help on
every subcommand, validate against a reference, report on a synthetic dry + wet run pair."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from drumpost_testdata import separated_bed, write_particles

from drumpost.cli import build_parser, main
from drumpost.writers import write_text_dump

SUBCOMMANDS = [
    "segregation",
    "stages",
    "snapshot",
    "animate",
    "forces",
    "pattern",
    "liquid",
    "validate",
    "report",
    "vtk",
    "info",
]


@pytest.mark.parametrize("cmd", SUBCOMMANDS)
def test_help_on_every_subcommand(cmd, capsys):
    with pytest.raises(SystemExit) as ei:
        main([cmd, "--help"])
    assert ei.value.code == 0
    assert "usage: drumpost " + cmd in capsys.readouterr().out


def make_run(
    root: Path, n_frames: int, mix_rate: float, seed: int, pairs: bool = True, log: bool = True
) -> Path:
    """Run folder in the cases' layout: frame k mixes a fraction 1 - exp(-mix_rate k) of the
    particles (their species labels shuffled) starting from the separated state."""
    rng = np.random.default_rng(seed)
    root.mkdir(parents=True)
    pos, radius, types = separated_bed(300, 2400, rng)
    n = pos.shape[0]
    for k in range(n_frames):
        frac = 1 - np.exp(-mix_rate * k)
        idx = rng.permutation(n)[: int(frac * n)]
        r, t = radius.copy(), types.copy()
        perm = rng.permutation(idx)
        r[idx], t[idx] = radius[perm], types[perm]
        write_particles(root / f"particles_{k * 10000}.dump", [(k * 10000, pos, r, t)])
    if pairs:
        # pairs between neighbours in id order (touching or not), cases' 19-column layout
        last = (n_frames - 1) * 10000
        i = np.arange(1, 200)
        x1, x2 = pos[i - 1], pos[i]
        d = np.linalg.norm(x2 - x1, axis=1)
        nrm = (x2 - x1) / d[:, None]
        f = -rng.uniform(0.01, 1.0, i.size)[:, None] * nrm
        delta = np.where(np.arange(i.size) % 3 == 0, -1e-4, 1e-5)
        rows = np.column_stack([x1, x2, i, i + 1, np.zeros(i.size), f, f, np.zeros_like(f), delta])
        write_text_dump(
            root / f"pairs_{last}.dump",
            [{"step": last, "data": rows, "columns": [f"c_pgl[{k}]" for k in range(1, 20)]}],
            label="ENTRIES",
        )
    if log:
        (root / "log.liggghts").write_text(
            "timestep 0.0002\ncompute pgl all pair/gran/local pos id force force_normal "
            "force_tangential delta\nfix rotate all move/mesh mesh drum rotate origin 0. 0. 0. "
            "axis 0. 1. 0. period 60\n"
        )
    return root


def read_rows(path: Path):
    with open(path) as fh:
        return list(csv.DictReader(fh))


def test_segregation_csv_columns_time_and_no_overwrite(tmp_path: Path, capsys):
    run = make_run(tmp_path / "dry", 6, 0.8, 1, pairs=False, log=False)
    files = sorted(str(p) for p in run.glob("particles_*.dump"))
    out = tmp_path / "S.csv"
    assert main(["segregation", *files, "--csv", str(out), "--no-progress"]) == 0
    rows = read_rows(out)
    assert list(rows[0]) == ["step", "time", "revolutions", "S"]
    assert [int(r["step"]) for r in rows] == [0, 10000, 20000, 30000, 40000, 50000]
    assert rows[0]["time"] == "" and rows[0]["revolutions"] == ""  # unknown without dt/log
    assert float(rows[0]["S"]) == pytest.approx(0.5, abs=1e-12)  # separated, 1:1 volumes
    assert float(rows[-1]["S"]) < 0.3  # mostly shuffled; the random-mix floor is ~0.2 here
    before = out.read_text()
    assert main(["segregation", *files, "--csv", str(out), "--dt", "1e-4"]) == 2
    assert "use --force" in capsys.readouterr().err and out.read_text() == before
    assert (
        main(
            [
                "segregation",
                *files,
                "--csv",
                str(out),
                "--dt",
                "1e-4",
                "--rpm",
                "2",
                "--force",
                "--no-progress",
            ]
        )
        == 0
    )
    rows = read_rows(out)
    assert float(rows[3]["time"]) == pytest.approx(3.0)  # 30000 * 1e-4 s
    assert float(rows[3]["revolutions"]) == pytest.approx(0.1)  # 3 s at 2 rpm


def test_segregation_overlay_of_run_folders_reads_log(tmp_path: Path):
    dry = make_run(tmp_path / "dry", 5, 0.5, 2)
    wet = make_run(tmp_path / "wet", 5, 1.0, 3)
    out, png = tmp_path / "S.csv", tmp_path / "S.png"
    assert (
        main(
            [
                "segregation",
                str(dry),
                str(wet),
                "--labels",
                "dry,wet",
                "--csv",
                str(out),
                "--plot",
                str(png),
                "--show-stages",
                "--no-progress",
            ]
        )
        == 0
    )
    rows = read_rows(out)
    assert list(rows[0]) == ["run", "step", "time", "revolutions", "S"]
    assert {r["run"] for r in rows} == {"dry", "wet"}
    r = [x for x in rows if x["run"] == "wet" and x["step"] == "40000"][0]
    assert float(r["time"]) == pytest.approx(8.0)  # dt 2e-4 from the log
    assert float(r["revolutions"]) == pytest.approx(8.0 / 60.0)  # period 60 s from the log
    assert png.stat().st_size > 5000


def test_validate_against_reference(tmp_path: Path, capsys):
    s = tmp_path / "run.csv"
    x = np.linspace(0, 6, 61)
    S = np.interp(x, [0, 1, 2, 6], [0.5, 0.2, 0.15, 0.15])
    with open(s, "w") as fh:
        fh.write("step,time,revolutions,S\n")
        for k, (xx, ss) in enumerate(zip(x, S)):
            fh.write(f"{k},{xx * 60},{xx},{ss}\n")
    ref = tmp_path / "ref.csv"
    ref.write_text(
        "# digitized by hand: test data, not an experiment\nrevolutions,S\n"
        + "".join(f"{xx},{ss + 0.01}\n" for xx, ss in zip(x[::5], S[::5]))
    )
    js = tmp_path / "v.json"
    assert (
        main(
            ["validate", str(s), "--labels", "dry", "--reference", f"dry={ref}", "--json", str(js)]
        )
        == 0
    )
    import json

    res = json.loads(js.read_text())
    assert res["references"][0]["rms_difference"] == pytest.approx(0.01, abs=1e-9)
    assert res["references"][0]["plateau_difference"] == pytest.approx(-0.01, abs=1e-9)
    assert {c["check"]: c["result"] for c in res["checks"]}["S0"] == "pass"
    # a run that starts mixed fails the S0 check -> exit status 1
    bad = tmp_path / "bad.csv"
    bad.write_text(
        "step,time,revolutions,S\n" + "".join(f"{k},{k},{k / 10},0.1\n" for k in range(10))
    )
    assert main(["validate", str(bad)]) == 1
    assert "FAIL  S0" in capsys.readouterr().out


def test_report_on_dry_and_wet_runs(tmp_path: Path):
    dry = make_run(tmp_path / "runs" / "drum_dry_test", 8, 0.4, 4)
    wet = make_run(tmp_path / "runs" / "drum_wet_test", 8, 0.9, 5)
    out = tmp_path / "report"
    assert (
        main(["report", str(dry), str(wet), "--labels", "dry,wet", "-o", str(out), "--no-progress"])
        == 0
    )
    for name in (
        "summary.md",
        "summary.html",
        "segregation.png",
        "snapshots.png",
        "segregation_dry.csv",
        "segregation_wet.csv",
        "stages.csv",
        "pattern.csv",
        "force_stats.csv",
        "checks.csv",
        "contacts_dry.png",
        "bridges_wet.png",
        "composition_wet.png",
        "force_distribution.png",
    ):
        assert (out / name).is_file(), name
    md = (out / "summary.md").read_text()
    # 8 frames: the steady stages hold fewer than 5 frames, too few for a plateau mean with an
    # uncertainty, so the comparison cannot be resolved (an ensemble report test resolves it)
    assert "| wet < dry | dry vs wet | not resolved |" in md
    stats = {r["label"]: r for r in read_rows(out / "force_stats.csv")}
    # 199 pairs k = 0..198, those with k % 3 == 0 separated (delta < 0): 67 bridges, 132 contacts
    assert int(stats["dry"]["n_contacts"]) == 132 and int(stats["dry"]["n_bridges"]) == 67
    assert float(stats["dry"]["coordination_number"]) == pytest.approx(2 * 132 / 2700)
    # report refuses to write into a non-empty folder without --force
    assert main(["report", str(dry), "-o", str(out), "--no-progress"]) == 2
    assert main(["report", str(dry), "-o", str(out), "--no-progress", "--force"]) == 0


def test_snapshot_animation_info_pattern(tmp_path: Path, capsys):
    run = make_run(tmp_path / "r", 3, 0.5, 6, pairs=False)
    files = [str(p) for p in sorted(run.glob("particles_*.dump"))]
    assert (
        main(
            ["snapshot", *files, "-o", str(tmp_path / "snap"), "--step", "0,20000", "--composition"]
        )
        == 0
    )
    assert (tmp_path / "snap" / "snapshot_20000.png").is_file()
    assert (tmp_path / "snap" / "composition_0.png").is_file()
    gif = tmp_path / "a.gif"
    assert main(["animate", *files, "-o", str(gif), "--no-progress"]) == 0
    from PIL import Image

    with Image.open(gif) as im:
        assert im.n_frames == 3
    assert main(["info", files[0]]) == 0
    assert "columns id type radius x y z vx vy vz" in capsys.readouterr().out
    assert main(["pattern", *files]) == 0
    assert main(["animate", *files, "-o", str(tmp_path / "a.avi")]) == 2


def test_parser_lists_all_subcommands():
    sub = [a for a in build_parser()._actions if a.dest == "command"][0]
    assert sorted(sub.choices) == sorted(SUBCOMMANDS)


def test_stages_command_and_multi_frame_gzip_run_folder(tmp_path: Path, capsys):
    # one multi-frame gzip file in dump/, no log: time and revolutions from --dt/--rpm
    rng = np.random.default_rng(8)
    pos, radius, types = separated_bed(200, 1600, rng)
    frames = []
    for k in range(8):
        idx = rng.permutation(len(pos))[: int((1 - np.exp(-0.6 * k)) * len(pos))]
        r, t = radius.copy(), types.copy()
        perm = rng.permutation(idx)
        r[idx], t[idx] = radius[perm], types[perm]
        frames.append((k * 500, pos, r, t))
    (tmp_path / "run" / "dump").mkdir(parents=True)
    write_particles(tmp_path / "run" / "dump" / "particles.dump.gz", frames)
    out = tmp_path / "rep"
    assert (
        main(
            [
                "report",
                str(tmp_path / "run"),
                "-o",
                str(out),
                "--dt",
                "0.002",
                "--rpm",
                "3",
                "--no-progress",
            ]
        )
        == 0
    )
    rows = read_rows(out / "segregation_run.csv")
    assert len(rows) == 8 and float(rows[7]["time"]) == pytest.approx(7.0)
    assert float(rows[7]["revolutions"]) == pytest.approx(7.0 * 3 / 60)
    assert "no pair dumps found" in (out / "summary.md").read_text()
    capsys.readouterr()
    assert main(["stages", str(out / "segregation_run.csv")]) == 0
    import json

    st = json.loads(capsys.readouterr().out)
    assert st["x"] == "revolutions" and st["S0"] == pytest.approx(0.5, abs=1e-12)


def test_segregation_prints_csv_without_file(tmp_path: Path, capsys):
    run = make_run(tmp_path / "r", 2, 1.0, 9, pairs=False, log=False)
    assert main(["segregation", *map(str, sorted(run.glob("particles_*"))), "--quiet"]) == 0
    assert capsys.readouterr().out == ""
    assert main(["segregation", *map(str, sorted(run.glob("particles_*")))]) == 0
    out = capsys.readouterr().out.splitlines()
    assert "step,time,revolutions,S" in out and out[-1].startswith("10000,,,")


def test_cell_auto_uses_the_drum_diameter(tmp_path: Path, capsys):
    run = make_run(tmp_path / "r", 3, 0.7, 10, pairs=False)
    with open(run / "log.liggghts", "a") as fh:
        fh.write("drum: D = 0.5 m, L = 0.015 m\n")  # the cases' print line
    a, b = tmp_path / "auto.csv", tmp_path / "fixed.csv"
    assert main(["segregation", str(run), "--cell", "auto", "--csv", str(a), "--quiet"]) == 0
    assert main(["segregation", str(run), "--cell", "0.02", "--csv", str(b), "--quiet"]) == 0
    assert a.read_text() == b.read_text()  # 500 mm / 25 = 20 mm > 2 x 4 mm
    c = tmp_path / "c.csv"
    assert main(["segregation", str(run), "--cell", "0.05", "--csv", str(c), "--quiet"]) == 0
    assert a.read_text() != c.read_text()
    with pytest.raises(SystemExit):
        main(["segregation", str(run), "--cell", "-1"])
    assert "cell size must be > 0" in capsys.readouterr().err


def test_report_survives_a_run_stopped_while_writing(tmp_path: Path, capsys):
    run = make_run(tmp_path / "r", 6, 0.5, 11)
    last = run / "particles_50000.dump"
    last.write_text(last.read_text()[:5000])
    pairs = run / "pairs_50000.dump"
    pairs.write_text(pairs.read_text()[:3000])
    out = tmp_path / "rep"
    assert main(["report", str(run), "-o", str(out), "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert "particles_50000.dump" in err and "last frame is truncated" in err
    assert len(read_rows(out / "segregation_r.csv")) == 5  # the complete frames
    assert "no complete pair frame" in (out / "summary.md").read_text()


def test_empty_frame_gives_an_empty_S_field(tmp_path: Path):
    rng = np.random.default_rng(12)
    pos, radius, types = separated_bed(50, 400, rng)
    p = write_particles(
        tmp_path / "particles.dump",
        [(0, pos[:0], radius[:0], types[:0]), (100, pos, radius, types)],
    )
    out = tmp_path / "S.csv"
    assert main(["segregation", str(p), "--csv", str(out), "--quiet"]) == 0
    rows = read_rows(out)
    assert rows[0]["S"] == "" and float(rows[1]["S"]) == pytest.approx(0.5, abs=1e-12)
