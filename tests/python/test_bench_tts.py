"""Time to solution of a full case (benchmarks/benchkit/tts.py) on synthetic results: the hours
are steps x time per step / (P E(P)), the steps 360 s / dt, and each setting carries the
ensemble study's verdict for each case."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest
from benchkit import tts

REPO = Path(__file__).resolve().parents[2]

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


def _case_input(name: str) -> float:
    """A default of cases/drum_common.in (`variable NAME index VALUE`), read here directly."""
    text = (REPO / "cases" / "drum_common.in").read_text()
    return float(re.search(rf"^variable\s+{name}\s+index\s+(\S+)", text, re.M).group(1))


def _full_case_steps() -> float:
    """360 s / dt of the full case, dt = t_c / steps_per_tc with the damped linear oscillator's
    contact time t_c = pi / (omega0 sqrt(1 - zeta^2)) of two small beads (m* = m_small / 2,
    k_n = kn_seed at the full drum's D = D_seed), zeta from e: ln e = -pi zeta / sqrt(1 - zeta^2)
    (docs/stability.md); written here, not taken from tts.case_dt."""
    m_small = _case_input("density") * math.pi / 6.0 * _case_input("d_small") ** 3
    ln_e = math.log(_case_input("restitution"))
    zeta = -ln_e / math.sqrt(math.pi**2 + ln_e**2)
    t_c = math.pi / (math.sqrt(_case_input("kn_seed") / (0.5 * m_small)) * math.sqrt(1 - zeta**2))
    return 360.0 / (t_c / _case_input("steps_per_tc"))


def test_hours_are_steps_times_step_time_over_ranks_times_efficiency(tmp_path: Path) -> None:
    steps = _full_case_steps()
    # docs/drum-cases.md: full preset t_c = 2.27e-4 s, dt = t_c/8 = 2.84e-5 s, 1.27e7 steps
    assert 360.0 / steps == pytest.approx(2.84e-5, rel=2e-3) and round(steps, -5) == 1.27e7
    want = {
        1: (steps * 0.04, steps * 0.08),  # 1 core
        2: (steps * 0.04 / 2.0, steps * 0.08 / 1.6),  # measured speedups
        16: (steps * 0.04 / (16 * 0.5), steps * 0.08 / (16 * 0.5)),  # P E(P)
        64: (steps * 0.04 / (64 * 0.25), steps * 0.08 / (64 * 0.25)),
    }
    t = tts.table_of(_rows(), None, 1.0)
    assert t["steps"] == pytest.approx(steps, rel=1e-12)
    for p, (t_dry, t_wet) in want.items():
        assert t["hours"][(p, "dry")] == pytest.approx(t_dry / 3600.0, rel=1e-12), p
        assert t["hours"][(p, "wet")] == pytest.approx(t_wet / 3600.0, rel=1e-12), p
    # the table prints them: steps to 3 digits, hours to 2 (below 10 h) or whole hours
    default = _cells(tts.markdown(_rows(), tmp_path, []).splitlines()[2])
    assert default[1] == f"{steps:.3g}"
    for col, p in zip((2, 3, 4, 5), (1, 2, 16, 64)):
        cells = [f"{h / 3600:.2g} h" if h < 36000 else f"{h / 3600:.0f} h" for h in want[p]]
        assert default[col] == " / ".join(cells), (col, default[col])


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


def test_hours_per_revolution_are_a_60_s_revolution_at_the_measured_step_times() -> None:
    """One revolution of the paper's drum is 60 s at 1 rpm: 60 s / dt steps, at the 1-rank step
    time and on 2 ranks at the measured speedup."""
    steps_per_rev = _full_case_steps() * 60.0 / 360.0
    rows = {
        r["quantity"]: r["value"]
        for r in tts._per_revolution(tts.table_of(_rows(), None, 1.0), "x")
    }
    assert rows["dry hours per revolution on 1 rank"] == pytest.approx(
        steps_per_rev * 0.04 / 3600.0, rel=1e-12
    )
    assert rows["wet hours per revolution on 2 ranks"] == pytest.approx(
        steps_per_rev * 0.08 / 1.6 / 3600.0, rel=1e-12
    )
