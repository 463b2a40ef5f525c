"""The real `test`-preset runs, dry and wet, go through `drumpost report` end to end.

Independent expectations: at t = 0 every 20 mm cell holds one species only (large right, small
left of the axis, which is a cell edge), so the paper's index is S0 = sqrt(a (1 - a)) with a the
solid-volume fraction of one species over the whole drum (docs/postprocessing.md); and every
part of the report that the run folders support is written.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import drum_outputs as do
import pytest

from drumpost.cli import main as drumpost


def test_report_of_dry_and_wet_test_runs(tmp_path: Path, dry_run, wet_run) -> None:
    dry, wet = dry_run, wet_run
    out = tmp_path / "report"
    assert (
        drumpost(
            ["report", str(dry.rundir), str(wet.rundir), "--labels", "dry,wet", "-o", str(out)]
        )
        == 0
    )
    for name in (
        "summary.md",
        "summary.html",
        "segregation.png",
        "segregation_dry.csv",
        "segregation_wet.csv",
        "checks.csv",
    ):
        assert (out / name).is_file(), name

    for label, run in (("dry", dry), ("wet", wet)):
        first = do.read_dump(do.frames(run.rundir, "particles")[0])
        r = first.col("radius")
        v_large = float(((r > r.mean()) * r**3).sum())
        a = v_large / float((r**3).sum())
        with open(out / f"segregation_{label}.csv") as f:
            rows = list(csv.DictReader(f))
        assert float(rows[0]["S"]) == pytest.approx(math.sqrt(a * (1 - a)), rel=1e-9)
        assert len(rows) == len(do.frames(run.rundir, "particles"))
