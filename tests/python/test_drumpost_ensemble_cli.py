"""`drumpost validate` and `drumpost report` with ensembles (--group LABEL RUN [RUN ...]).

Members are built with known plateaus: S CSVs from constructed curves with frame noise, and run
folders whose frames mix a fixed share of the particles (more for the wet members), so the
expected verdicts follow from the construction.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
from drumpost_testdata import separated_bed, write_particles

from drumpost.cli import main

X = np.arange(0, 6.0001, 0.05)


def s_csv(path: Path, knots, rng, sigma=0.008, offset=0.0, x=X) -> str:
    S = np.interp(x, *zip(*knots)) + offset + sigma * rng.standard_normal(x.size)
    S[0] = knots[0][1]
    with open(path, "w") as fh:
        fh.write("step,time,revolutions,S\n")
        for k, (xx, s) in enumerate(zip(x, S)):
            fh.write(f"{1000 * k},{60 * xx},{xx},{s}\n")
    return str(path)


DRY = [(0, 0.5), (1, 0.30), (2.0, 0.258), (6, 0.258)]
WET = [(0, 0.5), (1, 0.18), (2.0, 0.213), (6, 0.213)]


def members(tmp: Path, label: str, knots, rng, k=3):
    return [
        s_csv(tmp / f"{label}_s{j}.csv", knots, rng, offset=0.004 * rng.standard_normal())
        for j in range(k)
    ]


def test_validate_ensembles_resolve_wet_below_dry_and_write_plateaus(tmp_path: Path, capsys):
    rng = np.random.default_rng(7)
    dry, wet = members(tmp_path, "dry", DRY, rng), members(tmp_path, "wet", WET, rng)
    js, png = tmp_path / "v.json", tmp_path / "v.png"
    argv = ["validate", "--group", "dry", *dry, "--group", "wet", *wet]
    assert main([*argv, "--json", str(js), "--plot", str(png)]) == 0
    assert png.stat().st_size > 5000
    out = capsys.readouterr().out
    assert "resolved: S_wet < S_dry" in out and "member pairs" in out
    res = json.loads(js.read_text())
    pl = {p["label"]: p for p in res["plateaus"]}
    for label, plateau in (("dry", DRY[-1][1]), ("wet", WET[-1][1])):  # constructed plateaus
        assert pl[label]["kind"] == "ensemble" and pl[label]["members"] == 3
        assert pl[label]["ci95_low"] < plateau < pl[label]["ci95_high"], pl[label]
    checks = {(c["check"], c["run"]): c["result"] for c in res["checks"]}
    assert checks[("wet < dry", "dry vs wet")] == "pass"


def test_validate_compares_an_ensemble_mean_with_a_reference_curve(tmp_path: Path):
    """Four members whose noise and offsets cancel in pairs: their mean is the constructed curve
    exactly, so the mean's rms difference from the curve raised by 0.01 is 0.01 (any single
    member, or a mean that missed a member, is off by its noise: 0.008 per frame)."""
    rng = np.random.default_rng(6)
    S = np.interp(X, *zip(*WET))
    wet = []
    for _ in range(2):
        dev = 0.004 * rng.standard_normal() + 0.008 * rng.standard_normal(X.size)
        for sign in (1.0, -1.0):
            path = tmp_path / f"wet_s{len(wet)}.csv"
            rows = "".join(f"{1000 * k},{60 * x},{x},{s}\n" for k, (x, s) in
                           enumerate(zip(X, S + sign * dev)))  # fmt: skip
            path.write_text("step,time,revolutions,S\n" + rows)
            wet.append(str(path))
    ref = tmp_path / "ref.csv"  # the constructed curve itself, 0.01 higher
    ref.write_text("# test data\nrevolutions,S\n" + "".join(
        f"{x},{np.interp(x, *zip(*WET)) + 0.01}\n" for x in X[10::10]))  # fmt: skip
    js = tmp_path / "v.json"
    argv = ["validate", "--group", "wet", *wet, "--reference", f"wet={ref}", "--json", str(js)]
    assert main(argv) == 0
    r = json.loads(js.read_text())["references"][0]
    assert r["run"] == "wet" and r["n_compared"] == X[10::10].size
    assert abs(r["rms_difference"] - 0.01) < 1e-9


def test_validate_refuses_an_ensemble_member_with_another_output_schedule(tmp_path, capsys):
    rng = np.random.default_rng(8)
    good = members(tmp_path, "dry", DRY, rng, k=2)
    odd = s_csv(tmp_path / "dry_odd.csv", DRY, rng, x=X[::2])
    assert main(["validate", "--group", "dry", *good, odd]) == 2
    err = capsys.readouterr().err
    assert "dry_odd" in err and "output schedule" in err


def test_group_without_runs_or_with_a_path_as_label_is_refused(tmp_path, capsys):
    rng = np.random.default_rng(9)
    one = s_csv(tmp_path / "a.csv", DRY, rng)
    assert main(["validate", one, "--group", "dry"]) == 2
    assert "--group dry: no runs" in capsys.readouterr().err
    assert main(["validate", "--group", one, one]) == 2
    assert "the first value is the group's label" in capsys.readouterr().err


def mixing_run(root: Path, share: float, seed: int, n_frames: int = 14) -> Path:
    """Frame k mixes a share (1 - exp(-0.9 k)) of the particles (species labels shuffled)."""
    rng = np.random.default_rng(seed)
    root.mkdir(parents=True)
    pos, radius, types = separated_bed(120, 960, rng)
    n = pos.shape[0]
    for k in range(n_frames):
        idx = rng.permutation(n)[: int(share * (1 - np.exp(-0.9 * k)) * n)]
        r, t = radius.copy(), types.copy()
        perm = rng.permutation(idx)
        r[idx], t[idx] = radius[perm], types[perm]
        write_particles(root / f"particles_{k * 10000}.dump", [(k * 10000, pos, r, t)])
    (root / "log.liggghts").write_text(
        "timestep 0.0002\nfix rotate all move/mesh mesh drum rotate origin 0. 0. 0. "
        "axis 0. 1. 0. period 60\n"
    )
    return root


def test_report_of_two_ensembles_shows_plateaus_members_and_the_verdict(tmp_path: Path):
    runs = tmp_path / "runs"
    dry = [str(mixing_run(runs / f"dry_s{j}", 0.45, 10 + j)) for j in range(2)]
    wet = [str(mixing_run(runs / f"wet_s{j}", 0.9, 20 + j)) for j in range(2)]
    out = tmp_path / "report"
    argv = ["report", "--group", "dry", *dry, "--group", "wet", *wet, "-o", str(out)]
    assert main([*argv, "--no-progress", "--dpi", "40", "--times", "26"]) == 0
    for name in ("plateaus.csv", "members.csv", "segregation.png", "segregation_dry_s0.csv"):
        assert (out / name).is_file(), name
    with open(out / "members.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["member"] for r in rows] == ["dry_s0", "dry_s1", "wet_s0", "wet_s1"]
    assert all(r["pattern"] for r in rows)
    md = (out / "summary.md").read_text()
    assert "## Plateau means and their uncertainty" in md and "## Ensemble members" in md
    row = next(ln for ln in md.splitlines() if ln.startswith("| wet < dry |"))
    assert "| pass |" in row and "resolved: S_wet < S_dry" in row and "95% CI" in row
