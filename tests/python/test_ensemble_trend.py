"""The scale trend's rows (studies/studies/trend.py, `studies trend`) on synthetic findings
folders written here (the helpers also serve test_trend_scale_fit.py and the compare tests): the
time to steady state from window strings computed by hand, forces in units of the small bead's
weight, a one-member scale with its own SE; a missing input is a one-line error naming the
command that makes it."""

from __future__ import annotations

import csv
import json
import math
import statistics
from pathlib import Path

import numpy as np
import pytest

from studies import trend
from studies._cli import main as studies_main

REPO = Path(__file__).resolve().parents[2]

SETTING = "f0.1_k1"
M_S_G = 2500.0 * math.pi / 6.0 * 0.002**3 * 9.81  # the paper's glass beads: d 2 mm, 2500 kg/m^3
PAIRS = [[10000019 + 2 * k, 20000003 + 2 * k] for k in range(6)]
SPREAD = np.array([-1.5, -0.5, 0.5, 1.5])  # member deviations / sigma: mean 0
SIGMA = 0.004
SE = SIGMA * float(np.std(SPREAD, ddof=1)) / 2.0  # SE of the mean of the four members


def write_config(path: Path, scales_mm: list[float], seeds: int = 4) -> Path:
    lines = [f"seed_pairs = {PAIRS}", ""]
    for d in scales_mm:
        lines += [
            f"[studies.s{d:g}]",
            'preset = "test"',
            f"D = {d / 1000.0}",
            "revolutions = 2.0",
            'cases = ["dry", "wet"]',
            "settings = [[0.1, 1.0]]",
            f"seeds = {seeds}",
            "",
        ]
    path.write_text("\n".join(lines))
    return path


def _csv(path: Path, rows: list[dict]) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def write_findings(
    results: Path,
    study: str,
    means: dict[str, np.ndarray],
    windows: dict[str, list[str]] | None = None,
    force_n: float = 3.0,
    core: dict[str, np.ndarray] | None = None,
) -> Path:
    """A findings folder with one plateaus.csv row per case (mean and SE of the given member
    means), members.csv (each member's window), pattern.csv and force_stats.csv (mean contact
    force force_n x m_s g, bridge force half of it; core contrast 0.5 or the given member
    values)."""
    folder = results / study / f"findings_{SETTING}"
    folder.mkdir(parents=True)
    plateaus, members, patterns, forces = [], [], [], []
    for case, m in means.items():
        k = len(m)
        se = float(np.std(m, ddof=1) / math.sqrt(k)) if k > 1 else SE
        plateaus.append(
            {"label": case, "kind": "ensemble" if k > 1 else "time average", "members": k}
            | {"window_start": 1.0, "window_end": 1.97, "window_frames": 30}
            | {"steady_reached": True, "mean": float(np.mean(m)), "se": se, "dof": k - 1}
        )
        for j, v in enumerate(m):
            name = f"{case}_{SETTING}_s{j + 1}"
            win = windows[case][j] if windows else f"{0.5 + 0.1 * j:.3g}-1.97 (30 frames)"
            members.append(
                {"group": case, "member": name, "plateau_mean": v, "plateau_se": SE}
                | {"window": win, "steady_reached": True, "pattern": "moon"}
                | {"fast_share": 0.6 + 0.05 * j}
            )
            patterns.append(
                {"label": name, "pattern": "moon", "dominant_amplitude": 0.1 + 0.01 * j}
                | {"core_contrast": core[case][j] if core else 0.5}
            )
            forces.append(
                {"label": name, "bridges_complete": case == "wet", "bridges_per_particle": 4.0}
                | {"coordination_number": 4.0 + 0.1 * j, "share_contacts_above_mean": 0.35}
                | {"mean_contact_force": force_n * M_S_G, "max_contact_force": 10 * force_n * M_S_G}
                | {"mean_bridge_force": 0.5 * force_n * M_S_G if case == "wet" else ""}
            )
    _csv(folder / "plateaus.csv", plateaus)
    if any(len(m) > 1 for m in means.values()):
        _csv(folder / "members.csv", members)
    _csv(folder / "pattern.csv", patterns)
    _csv(folder / "force_stats.csv", forces)
    return folder


def series(tmp_path: Path, scales_mm: list[float], centres: list[float], spread: float = SIGMA):
    """Studies s<D> whose dry and wet members scatter by `spread` * SPREAD about `centres`."""
    config = write_config(tmp_path / "studies.toml", scales_mm)
    results = tmp_path / "results"
    for d, c in zip(scales_mm, centres):
        m = c + spread * SPREAD
        write_findings(results, f"s{d:g}", {"dry": m, "wet": m - 0.05})
    specs = [f"s{d:g}" for d in scales_mm]
    return trend.build(specs, config, results), config, results


def test_time_to_steady_state_is_the_mean_of_the_members_window_starts(tmp_path: Path):
    config = write_config(tmp_path / "studies.toml", [60.0])
    windows = [
        "1.47-1.97 (16 frames)",
        "0.967-1.97 (31 frames)",
        "0.5-1.97 (45 frames)",
        "0.8-1.97 (36 frames), steady state not reached",
    ]
    m = 0.3 + SIGMA * SPREAD
    write_findings(
        tmp_path / "r", "s60", {"dry": m, "wet": m}, windows={"dry": windows} | {"wet": windows}
    )
    row = trend.build(["s60"], config, tmp_path / "r")["rows"][0]
    starts = [1.47, 0.967, 0.5]  # the members that reached steady state
    assert row["t_ss members"] == 3
    assert row["t_ss [rev]"] == pytest.approx(statistics.mean(starts), rel=1e-12)
    assert row["t_ss SE [rev]"] == pytest.approx(statistics.stdev(starts) / math.sqrt(3), rel=1e-12)


def test_forces_are_in_units_of_the_small_bead_weight_and_bridges_only_wet(tmp_path: Path):
    doc, _, _ = series(tmp_path, [40.0], [0.3])
    dry, wet = doc["rows"]
    assert dry["m_s g [N]"] == pytest.approx(M_S_G, rel=1e-12)
    assert dry["mean contact force [m_s g]"] == pytest.approx(3.0, rel=1e-12)
    assert dry["max contact force [m_s g]"] == pytest.approx(30.0, rel=1e-12)
    assert dry["bridge members"] == 0 and math.isnan(dry["bridge / contact force [-]"])
    assert wet["bridge members"] == 4 and wet["bridge / contact force [-]"] == pytest.approx(0.5)
    assert wet["mean bridge force [m_s g]"] == pytest.approx(1.5, rel=1e-12)
    assert math.isnan(dry["mean bridge force [m_s g]"])
    assert dry["mode amplitude [-]"] == pytest.approx(0.115)  # mean of 0.10 .. 0.13
    assert dry["patterns"] == "moon 4/4"


def test_fast_fall_share_is_the_mean_of_the_members_shares(tmp_path: Path):
    doc, _, _ = series(tmp_path, [40.0], [0.3])
    shares = [0.6 + 0.05 * j for j in range(4)]  # write_findings' members
    for row in doc["rows"]:
        assert row["fast-fall share [-]"] == pytest.approx(statistics.mean(shares), rel=1e-12)
        se = statistics.stdev(shares) / math.sqrt(4)
        assert row["fast-fall share SE [-]"] == pytest.approx(se, rel=1e-12)


def test_one_member_per_case_keeps_the_runs_own_se_and_shows_na(tmp_path: Path):
    config = write_config(tmp_path / "studies.toml", [40.0], seeds=1)
    folder = write_findings(
        tmp_path / "r", "s40", {"dry": np.array([0.3]), "wet": np.array([0.25])}
    )
    assert not (folder / "members.csv").exists()  # drumpost writes none without an ensemble
    out = tmp_path / "out"
    trend.run(["s40"], config, tmp_path / "r", out, None)
    with open(out / "trend.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert rows[0]["S_ss SE [-]"] == f"{SE:.6g}" and rows[0]["S_ss SE kind"] == "time average"
    assert rows[0]["t_ss [rev]"] == "1" and rows[0]["t_ss SE [rev]"] == "nan"
    doc = json.loads((out / "trend.json").read_text())
    assert doc["rows"][0]["t_ss SE [rev]"] is None
    md = trend.markdown(doc)
    assert "| 0.3000 ± " in md and "1.00 ± n/a (1)" in md
    assert "no prediction at 500 mm: no ensemble scale" in doc["scale fits"]["fits"][0]["sentence"]
    assert "one run per case, its SE without the spread between insertion seeds" in md


def test_a_missing_findings_folder_or_file_names_the_command(tmp_path: Path, capsys):
    config = write_config(tmp_path / "studies.toml", [40.0, 60.0])
    results = tmp_path / "r"
    folder = write_findings(results, "s40", {"dry": 0.3 + SPREAD, "wet": 0.2 + SPREAD})
    argv = ["--config", str(config), "--results", str(results), "trend", "s40", "s60"]
    assert studies_main([*argv, "--figure", "none"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "findings_f0.1_k1: no findings folder" in err
    assert "studies findings s60 --setting 0.1 1" in err
    (folder / "force_stats.csv").unlink()
    assert studies_main([*argv[:-1], "--figure", "none"]) == 2
    err = capsys.readouterr().err.strip()
    assert "force_stats.csv: missing" in err and "studies findings s40 --setting 0.1 1" in err


def test_an_unknown_setting_and_a_bad_min_members_are_refused(tmp_path: Path, capsys):
    config = write_config(tmp_path / "studies.toml", [40.0])
    base = ["--config", str(config), "--results", str(tmp_path)]
    assert studies_main([*base, "trend", "s40:f0.3_k1", "--figure", "none"]) == 2
    assert "'f0.3_k1' is not a setting of s40 (settings: f0.1_k1)" in capsys.readouterr().err
    assert studies_main([*base, "findings", "s40", "--min-members", "0"]) == 2
    assert "--min-members must be >= 1, got 0" in capsys.readouterr().err
