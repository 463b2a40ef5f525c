"""benchmarks/liquid_anchor.py's analysis on tiny synthetic run folders (no LIGGGHTS).

Expected values are computed here by hand from the two models' rules:
  easo bridge  V = c_1 (4/3 pi r_1^3) phi_12 + c_2 (4/3 pi r_2^3) phi_21,
               phi_ab = 1/2 (1 - sqrt(1 - r_b^2/(r_a + r_b)^2)); the films keep their liquid
  easo rupture the bridge goes back in proportion to the particle volumes, each film gives back
               its own share: the sum of the films is unchanged
  pack         films + bridges constant (the budget line)
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import liquid_anchor as la
import pytest

C = 0.03
R1, R2 = 1.0e-3, 2.0e-3
V1, V2 = 4.0 / 3.0 * math.pi * R1**3, 4.0 / 3.0 * math.pi * R2**3
PHI12 = 0.5 * (1.0 - math.sqrt(1.0 - (R2 / (R1 + R2)) ** 2))
PHI21 = 0.5 * (1.0 - math.sqrt(1.0 - (R1 / (R1 + R2)) ** 2))
# three particles: 1 (small), 2 (large), 3 (small, far away)
RADII = {1: R1, 2: R2, 3: R1}
TYPES = {1: 1, 2: 2, 3: 1}


def _particles(path: Path, step: int, liquid_cols: list[str], values: dict[int, list[float]]):
    cols = "id type radius x y z " + " ".join(liquid_cols)
    lines = ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(len(values))]
    lines += ["ITEM: BOX BOUNDS ff ff ff", "-1 1", "-1 1", "-1 1", f"ITEM: ATOMS {cols}"]
    for k, v in values.items():
        lines.append(f"{k} {TYPES[k]} {RADII[k]!r} 0 0 {k} " + " ".join(repr(x) for x in v))
    path.write_text("\n".join(lines) + "\n")


def _pairs(path: Path, step: int, pairs: list[tuple[int, int]]):
    header = " ".join(f"c_pgl[{k}]" for k in range(1, 20))
    lines = ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ENTRIES", str(len(pairs))]
    lines += ["ITEM: BOX BOUNDS ff ff ff", "-1 1", "-1 1", "-1 1", f"ITEM: ENTRIES {header}"]
    for a, b in pairs:
        row = [0.0] * 19
        row[6], row[7] = a, b
        lines.append(" ".join(repr(x) for x in row))
    path.write_text("\n".join(lines) + "\n")


def _stock_folder(tmp: Path) -> Path:
    """Step 0: no bridge; 10: bridge 1-2 (listed twice, as by two ranks); 20: it ruptured."""
    d = tmp / "stock"
    d.mkdir()
    (d / "run.params").write_text("case drum_wet\ndt 0.001\n")
    v0 = C * (V1 + V2 + V1)
    films = [
        "drum: stock films step 900 atoms 3 films 7",
        f"drum: stock films step 0 atoms 3 films {v0!r}",
    ]
    films.append(f"drum: stock films step 10 atoms 3 films {v0 * (1 + 1e-13)!r}")
    (d / "log.liggghts").write_text("\n".join(films) + "\n")
    c = {k: [C] for k in RADII}
    vb = C * V1 * PHI12 + C * V2 * PHI21
    g1 = vb * V1 / (V1 + V2)  # easo's split to the particle volumes
    after = {1: [C + (g1 - C * V1 * PHI12) / V1], 2: [C + (vb - g1 - C * V2 * PHI21) / V2], 3: [C]}
    for step, content, pairs in ((0, c, []), (10, c, [(1, 2), (2, 1)]), (20, after, [])):
        _particles(d / f"particles_{step}.dump", step, ["f_surfaceLiquidContent"], content)
        _pairs(d / f"pairs_{step}.dump", step, pairs)
    return d


def _pack_folder(tmp: Path) -> Path:
    d = tmp / "pack"
    d.mkdir()
    (d / "run.params").write_text("case drum_wet\ndt 0.002\n")
    v0 = C * (V1 + V2 + V1)
    log = ["drum: liquid budget step 500 atoms 3 films 1 bridges 0 total 1"]  # the fill
    for step, bridge in ((0, 0.0), (10, 0.4 * v0), (20, 0.1 * v0)):
        films = v0 - bridge
        log.append(
            f"drum: liquid budget step {step} atoms 3 films {films!r} bridges {bridge!r} "
            f"total {films + bridge!r}"
        )
    (d / "log.liggghts").write_text("\n".join(log) + "\n")
    cols = ["f_liquidFilm", "f_liquidInBridges"]
    start = {k: [C * 4.0 / 3.0 * math.pi * r**3, 0.0] for k, r in RADII.items()}
    _particles(d / "particles_0.dump", 0, cols, start)
    end = {1: [0.5 * C * V1, 0.5 * C * V1], 2: [C * V2, 0.0], 3: [C * V1, 0.0]}
    _particles(d / "particles_20.dump", 20, cols, end)
    return d


@pytest.fixture()
def summary(tmp_path: Path) -> dict:
    la.analyse(_stock_folder(tmp_path), _pack_folder(tmp_path), C, tmp_path / "out", None)
    return json.loads((tmp_path / "out" / "summary.json").read_text())


def test_easo_excess_is_the_hand_computed_bridge_volume(summary: dict):
    v0 = C * (V1 + V2 + V1)
    vb = C * V1 * PHI12 + C * V2 * PHI21
    s = summary["stock"]
    assert summary["initial_m3"]["stock"] == pytest.approx(v0, rel=1e-14)
    assert s["total_max"] == pytest.approx(vb / v0, rel=1e-12)
    assert s["total_end"] == pytest.approx(0.0, abs=1e-15)
    assert s["films_max"] == pytest.approx(0.0, abs=1e-15)
    assert s["films_min"] == pytest.approx(0.0, abs=1e-15)
    assert summary["stock_films_print_max_abs_rel"] == pytest.approx(1e-13, rel=1e-3)


def test_easo_end_films_follow_its_volume_split(summary: dict):
    vb = C * V1 * PHI12 + C * V2 * PHI21
    small = summary["stock"]["end_films"]["type1"]
    large = summary["stock"]["end_films"]["type2"]
    f1 = 1.0 + (vb * V1 / (V1 + V2) - C * V1 * PHI12) / (C * V1)
    assert small["min"] == pytest.approx(f1, rel=1e-9)
    assert small["max"] == pytest.approx(1.0, rel=1e-9)
    assert large["mean"] == pytest.approx(1.0 + (vb * V2 / (V1 + V2) - C * V2 * PHI21) / (C * V2))


def test_pack_total_is_constant_and_the_fill_lines_are_skipped(summary: dict):
    p = summary["pack"]
    assert summary["pack_total_max_abs_rel"] < 1e-12
    assert p["total_end"] == pytest.approx(0.0, abs=1e-12)
    assert p["bridges_end"] == pytest.approx(0.1, rel=1e-12)
    assert summary["pack"]["end_films"]["type1"]["min"] == pytest.approx(0.5, rel=1e-12)


def test_totals_csv_has_a_row_per_output(tmp_path: Path, summary: dict):
    rows = (tmp_path / "out" / "totals.csv").read_text().splitlines()
    assert rows[0].startswith("model,step,time_s")
    assert sum(r.startswith("stock,") for r in rows) == 3
    assert sum(r.startswith("pack,") for r in rows) == 3
    assert "pack,20,0.04," in "\n".join(rows)


def test_help_runs():
    with pytest.raises(SystemExit) as e:
        la.main(["--help"])
    assert e.value.code == 0
