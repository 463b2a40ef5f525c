"""`studies liquid` on synthetic wet members: drumpost liquid over the finished members' last
frames, the ensemble's held content per cell the mean of the members' with the Student-t
interval, the kept files in liquid_<setting>/ and the command that made them."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from drumpost_testdata import write_particles
from scipy import stats

from studies._cli import main as studies_main

C0 = 0.03
CONFIG = """seed_pairs = [[15485863, 32452843], [15485867, 32452863], [15485917, 32452867]]
[studies.mig]
preset = "test"
D = 0.06
revolutions = 1
cases = ["wet"]
settings = [[0.2, 1.0]]
seeds = 3
cell = "auto"
"""
FACTORS = (0.9, 1.0, 1.2)  # member k: every particle holds FACTORS[k] c0 of its volume


def _member(root: Path, factor: float, seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = 300
    rr = 0.027 * np.sqrt(rng.random(n))
    phi = rng.random(n) * 2 * math.pi
    pos = np.column_stack([rr * np.cos(phi), rng.uniform(-0.007, 0.007, n), rr * np.sin(phi)])
    radius = np.where(np.arange(n) % 9 == 0, 0.002, 0.001)
    types = np.where(radius > 0.0015, 2, 1)
    held = factor * C0 * 4.0 / 3.0 * math.pi * radius**3
    extra = {"f_liquidFilm": 0.6 * held, "f_liquidInBridges": 0.4 * held}
    root.mkdir(parents=True)
    write_particles(root / "particles_0.dump", [(0, pos, radius, types, extra)])
    (root / "log.liggghts").write_text("timestep 0.0001\n")
    (root / "run.params").write_text(f"D 0.06\nliquid_content {C0}\n")


def test_the_ensemble_of_the_finished_members_is_kept_with_its_command(tmp_path: Path, capsys):
    (tmp_path / "studies.toml").write_text(CONFIG)
    for k, f in enumerate(FACTORS, start=1):
        _member(tmp_path / "runs" / "mig" / f"wet_f0.2_k1_s{k}", f, k)
        res = tmp_path / "results" / "mig" / f"wet_f0.2_k1_s{k}"
        res.mkdir(parents=True)
        (res / "member.json").write_text(json.dumps({"status": "complete", "files": {}}))
    argv = ["--config", str(tmp_path / "studies.toml"), "--runs", str(tmp_path / "runs")]
    argv += ["--results", str(tmp_path / "results"), "liquid", "mig"]
    assert studies_main(argv) == 0
    out = tmp_path / "results" / "mig" / "liquid_f0.2_k1"
    kept = {p.name for p in out.iterdir()}
    assert kept == {"liquid.csv", "liquid_series.csv", "liquid.png", "command.txt"}
    command = (out / "command.txt").read_text()
    assert command.startswith("drumpost liquid ") and command.count("wet_f0.2_k1_s") == 3
    rows = {(r["species"], r["ring"]): r for r in csv.DictReader((out / "liquid.csv").open())}
    both = rows["both", "all"]
    values = C0 * np.array(FACTORS)
    half = stats.t.ppf(0.975, 2) * values.std(ddof=1) / math.sqrt(3)
    assert int(both["members"]) == 3
    assert float(both["held_content"]) == pytest.approx(values.mean(), rel=1e-6)
    assert float(both["held_content_high"]) == pytest.approx(values.mean() + half, rel=1e-6)
    assert float(both["film_content"]) == pytest.approx(0.6 * values.mean(), rel=1e-6)
    assert "liquid of mig f0.2_k1" in capsys.readouterr().out
    series = list(csv.DictReader((out / "liquid_series.csv").open()))
    assert [(r["step"], r["species"]) for r in series] == [
        ("0", s) for s in ("small", "large", "both")
    ]
    assert float(series[0]["held_content"]) == pytest.approx(values.mean(), rel=1e-6)


def test_a_study_without_wet_members_is_refused(tmp_path: Path, capsys):
    (tmp_path / "studies.toml").write_text(CONFIG.replace('cases = ["wet"]', 'cases = ["dry"]'))
    argv = ["--config", str(tmp_path / "studies.toml"), "--runs", str(tmp_path / "runs")]
    assert studies_main([*argv, "--results", str(tmp_path / "results"), "liquid", "mig"]) == 2
    assert "no wet case" in capsys.readouterr().err


def test_drumpost_liquid_needs_the_starting_content(tmp_path: Path, capsys):
    # a run folder whose run.params has no liquid_content: refused, naming --content; with it
    # given the same folder is read
    from drumpost._cli import main as drumpost_main

    run = tmp_path / "run"
    _member(run, 1.0, 3)
    (run / "run.params").write_text("D 0.06\n")
    assert drumpost_main(["liquid", str(run), "--no-progress"]) == 2
    assert "no liquid_content in its run.params: pass --content" in capsys.readouterr().err
    assert drumpost_main(["liquid", str(run), "--no-progress", "--content", "0.3"]) == 2
    assert "--content must be in (0, 0.2], got 0.3" in capsys.readouterr().err
    assert drumpost_main(["liquid", str(run), "--no-progress", "--content", str(C0)]) == 0
