"""Time to solution of a full case (benchmarks/benchkit/tts.py) on synthetic results: the hours
are steps x time per step / (P E(P)), the steps 360 s / dt, and each setting carries the
ensemble study's verdict for each case."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "benchmarks"))

from benchkit import tts  # noqa: E402

MIXED = "full drum, mixed bed, inclined 30 deg, fix balance/slab (paper)"


def _row(group: str, quantity: str, value: float, scene: str = "full drum") -> dict:
    return {"group": group, "scene": scene, "quantity": quantity, "value": value, "unit": ""}


def _rows() -> list[dict]:
    return [
        _row("fullmpi", "lsd_dry_np1 time per step", 0.04),
        _row("fullmpi", "lsd_wet_np1 time per step", 0.08),
        _row("fullmpi", "lsd dry speedup 1 -> 2 ranks", 2.0),
        _row("fullmpi", "lsd wet speedup 1 -> 2 ranks", 1.6),
        _row("scaling", "16 ranks grid 16 1 1", 0.5, MIXED),
        _row("scaling", "64 ranks grid 64 1 1", 0.25, MIXED),
    ]


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip("|").split("|")]


def test_hours_are_steps_times_step_time_over_ranks_times_efficiency(tmp_path: Path) -> None:
    lines = tts.markdown(_rows(), tmp_path, []).splitlines()
    default = _cells(lines[2])
    steps = 360.0 / tts.case_dt()
    assert default[1] == f"{steps:.3g}"

    def hours(cell: str) -> list[float]:
        return [float(h.split()[0]) for h in cell.split(" / ")]

    for col, t_dry, t_wet in (
        (2, steps * 0.04, steps * 0.08),  # 1 core
        (3, steps * 0.04 / 2.0, steps * 0.08 / 1.6),  # measured speedups
        (4, steps * 0.04 / (16 * 0.5), steps * 0.08 / (16 * 0.5)),
        (5, steps * 0.04 / (64 * 0.25), steps * 0.08 / (64 * 0.25)),
    ):
        got = hours(default[col])
        for g, want in zip(got, (t_dry / 3600.0, t_wet / 3600.0)):
            assert math.isclose(g, want, rel_tol=0.05), (col, got, want)


def test_a_quarter_of_the_stiffness_halves_the_steps() -> None:
    # t_c ~ 1 / sqrt(k_n) at fixed damping ratio: four times softer, twice as long a contact
    assert math.isclose(tts.case_dt(kn=250.0), 2.0 * tts.case_dt(kn=1000.0), rel_tol=1e-12)


def test_each_setting_names_the_ensemble_verdict_of_each_case(tmp_path: Path) -> None:
    (tmp_path / "dry_settings.json").write_text(
        json.dumps(
            [
                {"setting": "f0.3_k0.25", "dt_over_tcrit": 0.3, "kn_factor": 0.25}
                | {"within_noise": "no", "members": 5}
            ]  # fmt: skip
        )
    )
    table = tts.markdown(_rows(), tmp_path, [(0.3, 0.25), (0.2, 1.0)])
    line = next(ln for ln in table.splitlines() if ln.startswith("| 0.3 t_crit"))
    assert "dry: no (5 members)" in line and "wet: not run yet" in line
    assert "dry: not run yet" in next(ln for ln in table.splitlines() if "| 0.2 t_crit" in ln)
