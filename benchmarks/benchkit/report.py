"""Result rows -> printed table, CSV and JSON."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Iterable, Mapping, Sequence

from studies.paths import portable

COLUMNS = ["group", "scene", "quantity", "value", "unit", "detail"]
Row = dict[str, object]  # one result row: the COLUMNS' values


def row(
    group: str, scene: str, quantity: str, value: float | None, unit: str = "", detail: str = ""
) -> Row:
    return {
        "group": group,
        "scene": scene,
        "quantity": quantity,
        "value": (
            None
            if value is None or (isinstance(value, float) and math.isnan(value))
            else float(value)
        ),
        "unit": unit,
        "detail": detail,
    }


def _fmt(v: object) -> str:
    if v is None:
        return "n/a"
    x = float(v)
    if x == 0.0:
        return "0"
    if abs(x) >= 1e5 or abs(x) < 1e-3:
        return f"{x:.3e}"
    return f"{x:.4g}"


def table(rows: Iterable[Mapping[str, object]]) -> str:
    rows = list(rows)
    cells = [
        [
            str(r["group"]),
            str(r["scene"]),
            str(r["quantity"]),
            _fmt(r["value"]),
            str(r["unit"]),
            str(r["detail"]),
        ]
        for r in rows
    ]
    head = COLUMNS
    widths = [max([len(h)] + [len(c[i]) for c in cells]) for i, h in enumerate(head)]
    widths[-1] = min(widths[-1], 70)

    def line(c):
        return "  ".join(x.ljust(w) for x, w in zip(c, widths)).rstrip()

    out = [line(head), line(["-" * w for w in widths])]
    out += [line(c) for c in cells]
    return "\n".join(out)


def write(out_dir: Path, rows: Sequence[Row], raw: Mapping[str, object]) -> None:
    """results.csv, results.json and table.txt; the repository's paths in them relative to it
    (studies.paths.portable), other folders of the machine by their last name only, so the
    committed results name no folder of the machine."""
    out_dir.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=COLUMNS)
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r[k] is None else r[k]) for k in COLUMNS})
    (out_dir / "results.csv").write_text(portable(buf.getvalue()))
    (out_dir / "results.json").write_text(
        portable(json.dumps({"rows": rows, "raw": raw}, indent=1, default=str))
    )
    (out_dir / "table.txt").write_text(portable(table(rows) + "\n"))


def markdown(rows: Iterable[Mapping[str, object]]) -> str:
    """The rows as Markdown tables, one per group (for benchmarks/README.md)."""
    out: list[str] = []
    group = None
    for r in rows:
        if r["group"] != group:
            group = r["group"]
            out += [
                "",
                f"### {group}",
                "",
                "| scene | quantity | value | unit | detail |",
                "|---|---|---|---|---|",
            ]
        detail = str(r["detail"]).replace("|", "/")
        out.append(
            f"| {r['scene']} | {r['quantity']} | {_fmt(r['value'])} | {r['unit']} | {detail} |"
        )
    return "\n".join(out).lstrip() + "\n"
