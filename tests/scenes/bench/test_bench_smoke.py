"""Smoke test of the benchmark command: `benchmarks/run.py --quick` completes and writes a
well-formed table. Timings are not checked here (they belong in benchmarks/README.md)."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
RUN = REPO / "benchmarks" / "run.py"
BINARY = Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts"))
COLUMNS = ["group", "scene", "quantity", "value", "unit", "detail"]


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    if not BINARY.exists():
        raise FileNotFoundError(f"{BINARY} not found: run `make build` or set LIGGGHTS_BIN")
    out = tmp_path_factory.mktemp("bench")
    proc = subprocess.run(
        [sys.executable, str(RUN), "--quick", "--out", str(out)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return out


def test_help_lists_the_groups() -> None:
    proc = subprocess.run(
        [sys.executable, str(RUN), "--help"], capture_output=True, text=True, timeout=60
    )
    assert proc.returncode == 0
    for word in ("--quick", "--out", "--groups", "models", "callgrind", "mpi", "full"):
        assert word in proc.stdout


def test_unknown_group_is_rejected() -> None:
    proc = subprocess.run(
        [sys.executable, str(RUN), "--groups", "nonsense"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode != 0
    assert "nonsense" in proc.stderr


def test_csv_table_is_well_formed(quick_run: Path) -> None:
    with open(quick_run / "results.csv", newline="") as f:
        reader = csv.DictReader(f)
        assert reader.fieldnames == COLUMNS
        rows = list(reader)
    assert rows, "empty table"
    for r in rows:
        assert r["group"] in {"models", "mpi"}
        assert r["quantity"]
        if r["value"]:
            float(r["value"])  # a number where there is a value
    # the dry comparison of the same scene, same binary, same steps is present and measured
    dry = [r for r in rows if r["quantity"].startswith("dry lsd / stock")]
    assert len(dry) == 1 and dry[0]["value"] and float(dry[0]["value"]) > 0.0
    speed = [r for r in rows if r["quantity"].startswith("speedup 1 -> 2 ranks")]
    assert speed and all(float(r["value"]) > 0.0 for r in speed if r["value"])


def test_json_matches_csv(quick_run: Path) -> None:
    data = json.loads((quick_run / "results.json").read_text())
    with open(quick_run / "results.csv", newline="") as f:
        n_csv = sum(1 for _ in csv.DictReader(f))
    assert len(data["rows"]) == n_csv
    assert data["raw"]["machine"]["cores"] >= 1
    table = (quick_run / "table.txt").read_text().splitlines()
    assert table[0].split() == COLUMNS
    assert len(table) == n_csv + 2


def test_full_drum_groups_without_a_settled_run_say_so(tmp_path: Path) -> None:
    """The full-drum groups need --full-from (a settled case run): without it they run nothing
    and leave a 'skipped' row and a message naming the option."""
    groups = "fullmpi,fullmpiwork,scaling"
    proc = subprocess.run(
        [sys.executable, str(RUN), "--groups", groups, "--out", str(tmp_path)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    for g in groups.split(","):
        assert f"group {g} not run: needs --full-from" in proc.stderr
    rows = json.loads((tmp_path / "results.json").read_text())["rows"]
    assert sorted(r["group"] for r in rows) == sorted(groups.split(","))
    assert all(r["quantity"] == "skipped" and r["value"] is None for r in rows)


def _tts_run(out: Path, results: dict) -> list[dict]:
    """`run.py --groups tts` on `results` as out/results.json: the rows it writes."""
    (out / "results.json").write_text(json.dumps(results))
    proc = subprocess.run(
        [sys.executable, str(RUN), "--groups", "tts", "--out", str(out)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    return json.loads((out / "results.json").read_text())["rows"]


def test_a_subset_run_keeps_the_other_rows_and_tts_reads_the_kept_ones(tmp_path: Path) -> None:
    """--groups tts runs nothing: the other groups' rows of results.json are kept as they were,
    and the tts hours follow the kept 1-rank time per step (hours = steps x t_step / speed):
    twice the dry step time, twice the dry hours, the wet ones unchanged."""
    committed = json.loads((REPO / "benchmarks" / "results" / "results.json").read_text())
    before = _tts_run(tmp_path, committed)
    kept = [r for r in committed["rows"] if r["group"] != "tts"]
    assert [r for r in before if r["group"] != "tts"] == kept
    slower = json.loads(json.dumps(committed))
    (t1,) = [
        r
        for r in slower["rows"]
        if (r["group"], r["quantity"]) == ("fullmpi", "lsd_dry_np1 time per step")
    ]
    t1["value"] *= 2.0
    after = _tts_run(tmp_path, slower)

    def hours(rows: list[dict]) -> dict[tuple[str, str], float]:
        return {
            (r["scene"], r["quantity"]): r["value"]
            for r in rows
            if r["group"] == "tts" and " hours on " in r["quantity"]
        }

    h0, h1 = hours(before), hours(after)
    assert h0 and h0.keys() == h1.keys()
    for key, h in h0.items():
        want = 2.0 * h if key[1].startswith("dry") else h
        assert h1[key] == pytest.approx(want, rel=1e-12), key
