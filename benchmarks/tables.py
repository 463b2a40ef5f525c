#!/usr/bin/env python3
"""Measurement tables of the docs, generated from the committed results.

A doc marks a generated table with

    <!-- table:NAME -->
    (generated; do not edit by hand)
    <!-- /table -->

and `benchmarks/tables.py` rewrites every such region from benchmarks/results/results.json
(the `benchmarks/run.py` groups) and docs/figures/accuracy_ladder*.csv (the accuracy ladder).
`--check` changes nothing and exits 1 if a region differs (tests/python/test_doc_tables.py runs
it), so a doc's numbers are always those of the committed results.

    .venv/bin/python benchmarks/tables.py            # rewrite the regions
    .venv/bin/python benchmarks/tables.py --check    # list stale regions, exit 1 if any
    .venv/bin/python benchmarks/tables.py --print NAME
"""

from __future__ import annotations

import argparse
import csv
import json
import re
import sys
from pathlib import Path
from typing import Callable, Iterable, Mapping, Optional

REPO = Path(__file__).resolve().parents[1]
from benchkit import tts  # noqa: E402
from benchkit.report import _fmt  # noqa: E402  (one number format for table.txt and the docs)

from studies import compare, trend  # noqa: E402
from studies.config import load_study  # noqa: E402

RESULTS = REPO / "benchmarks" / "results" / "results.json"
FIGURES = REPO / "docs" / "figures"
DOCS = ["README.md", "benchmarks/README.md", "postprocess/README.md", "docs/*.md"]
REGION = re.compile(r"(<!-- table:(?P<name>[\w.-]+) -->\n)(?P<body>.*?)(<!-- /table -->)", re.S)
Row = Mapping[str, object]


def _clean(detail: str) -> str:
    """Detail text for a doc: drop the target and load notes that run.py adds for its log."""
    detail = re.sub(r"target [^;]*; ?", "", detail)
    detail = re.sub(r";? ?load avg [^;]*", "", detail)
    detail = re.sub(r"\(/\S*/src/", "(src/", detail)  # no machine paths in the docs
    return detail.replace("|", "/").strip("; ")


def caption(data: Mapping, groups: Iterable[str]) -> str:
    """When, where and how the group's rows were made: its last invocation in results.json."""
    out = []
    for g in groups:
        inv = [i for i in data["raw"].get("invocations", []) if g in i["groups"]]
        if not inv:
            raise SystemExit(f"tables.py: results.json has no invocation of group {g!r}")
        m = inv[-1]["machine"]
        cmd = re.sub(r" --out \S+", "", inv[-1]["command"])
        out.append(
            f"`{g}`: {m['utc'][:10]} {m['utc'][11:16]} UTC, commit {m['git']}, `benchmarks/{cmd}`"
        )
    m = data["raw"]["machine"]
    return f"*Measured on {m['cpu']}, {m['cores']} cores. " + "; ".join(out) + ".*"


def pivot(
    rows: list[Row],
    pattern: str,
    cell: Callable[[Row], str] = lambda r: _fmt(r["value"]),
    first: str = "quantity",
    scene: Callable[[str], str] = str,
) -> str:
    """One line per quantity matching `pattern`, one column per scene."""
    rows = [r for r in rows if re.search(pattern, str(r["quantity"]))]
    scenes = list(dict.fromkeys(str(r["scene"]) for r in rows))
    quantities = list(dict.fromkeys(str(r["quantity"]) for r in rows))
    val = {(str(r["scene"]), str(r["quantity"])): r for r in rows}
    out = [
        "| " + " | ".join([first, "unit"] + [scene(s) for s in scenes]) + " |",
        "|" + "---|" * (len(scenes) + 2),
    ]
    for q in quantities:
        unit = next(str(val[s, q]["unit"]) for s in scenes if (s, q) in val)
        cells = [cell(val[s, q]) if (s, q) in val else "—" for s in scenes]
        out.append("| " + " | ".join([q, unit] + cells) + " |")
    return "\n".join(out)


def listing(rows: list[Row], pattern: str = ".") -> str:
    """The matching rows with their details."""
    out = ["| scene | quantity | value | unit | detail |", "|---|---|---|---|---|"]
    out += [
        f"| {r['scene']} | {r['quantity']} | {_fmt(r['value'])} | {r['unit']} | "
        f"{_clean(str(r['detail']))} |"
        for r in rows
        if re.search(pattern, str(r["quantity"]))
    ]
    return "\n".join(out)


def _scaling_cell(r: Row) -> str:
    hours = re.search(r"360 s at cases' dt: ([\d.]+) h", str(r["detail"]))
    return f"{float(r['value']):.2f}" + (f" ({float(hours.group(1)):.0f} h)" if hours else "")


def bench_table(group: str, body: Callable[[list[Row]], str]) -> Callable[[], str]:
    def make() -> str:
        data = json.loads(RESULTS.read_text())
        rows = [r for r in data["rows"] if r["group"] == group]
        if not rows:
            raise SystemExit(f"tables.py: results.json has no rows of group {group!r}")
        return body(rows) + "\n\n" + caption(data, [group])

    return make


def duration(data: Mapping) -> str:
    """Wall time of each group's last run (raw["seconds/GROUP"])."""
    secs = {k.split("/", 1)[1]: v for k, v in data["raw"].items() if k.startswith("seconds/")}
    return (
        "| group | " + " | ".join(secs) + " |\n|" + "---|" * (len(secs) + 1) + "\n"
        "| minutes | " + " | ".join(f"{v / 60:.1f}" for v in secs.values()) + " |"
    )


def ladder_markdown(path: Path) -> str:
    """The accuracy ladder (benchmarks/accuracy_ladder.py) as one Markdown table."""
    with open(path, newline="") as f:
        rungs = list(csv.DictReader(f))
    out = [
        "| rung | k_n [N/m] | dt / t_crit | dt [s] | D [mm] | wall [s] | CPU [s] "
        "| particle-steps/s | S RMS error | S end difference "
        "| mean / max overlap / d_small | KE / KE_ref - 1 | status |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rungs:
        x = {k: (v if k in ("name", "status") else float(v or "nan")) for k, v in r.items()}
        out.append(
            f"| {x['name']} | {x['kn']:g} | {x['fraction']:g} | {x['dt']:.3g} | "
            f"{1000 * x['D']:g} | {x['wall_total_s']:.0f} | {x['cpu_total_s']:.0f} | "
            f"{x['particle_steps_per_s']:.3g} | {x['S_rms_error']:.4f} | "
            f"{x['S_end_difference']:+.4f} | {x['overlap_mean_rel']:.2e} / "
            f"{x['overlap_max_rel']:.2e} | {x['ke_rel_to_reference']:+.3f} | {x['status']} |"
        )
    return "\n".join(out)


def ensemble_markdown(study: str, case: str) -> str:
    """The table that `studies report` writes for a study and case (its rule's verdict
    first)."""
    path = REPO / "studies" / "results" / study / f"{case}_table.md"
    return path.read_text().strip() if path.exists() else "(no finished member yet)"


def findings_markdown(study: str, setting: str) -> str:
    """The paper's checks on the dry and wet ensembles of one setting (studies findings):
    one line per check with its verdict at 95 %, then the pattern class of every member."""
    folder = REPO / "studies" / "results" / study / f"findings_{setting}"
    if not (folder / "checks.csv").exists():
        return (
            f"(no findings of {study} {setting} yet: studies findings {study}; "
            "one run per case: --min-members 1)"
        )
    with open(folder / "checks.csv", newline="") as fh:
        checks = list(csv.DictReader(fh))
    out = ["| finding (paper) | ensemble | verdict (95 %) | measured |", "|---|---|---|---|"]
    for c in checks:
        value = c["value"].replace("|", "/")
        out.append(f"| {c['check']}: {c['criterion']} | {c['run']} | **{c['result']}** | {value} |")
    members = []  # drumpost writes members.csv only for groups of more than one run
    if (folder / "members.csv").exists():
        with open(folder / "members.csv", newline="") as fh:
            members = list(csv.DictReader(fh))
    for group in dict.fromkeys(m["group"] for m in members):
        kinds = [m["pattern"] for m in members if m["group"] == group]
        counts = ", ".join(f"{k} {kinds.count(k)}/{len(kinds)}" for k in dict.fromkeys(kinds))
        out.append(f"| final pattern class | {group} | - | {counts} |")
    if not members and (folder / "pattern.csv").exists():  # one run per case: its own class
        with open(folder / "pattern.csv", newline="") as fh:
            for p in csv.DictReader(fh):
                out.append(f"| final pattern class | {p['label']} | - | {p['pattern']} |")
    n = {
        g: sum(m["group"] == g for m in members) for g in dict.fromkeys(m["group"] for m in members)
    }
    size = ", ".join(f"{k} {v} members" for k, v in n.items()) or "one run per case"
    flag = "" if members else " --min-members 1"
    rel = folder.relative_to(REPO)
    return "\n".join(out) + (
        f"\n\n*{size}; `studies findings {study}{flag}` "
        f"(the drumpost command: [{rel}/command.txt](../{rel}/command.txt)).*"
    )


def trend_markdown() -> str:
    """The paper's measures against drum size and the verdict on an extrapolation to 500 mm
    (studies trend: studies/results/trend/trend.json)."""
    path = REPO / "studies" / "results" / "trend" / "trend.json"
    if not path.exists():
        return "(no scale trend yet: studies trend STUDY STUDY ...)"
    return trend.markdown(json.loads(path.read_text()))


def compare_markdown(a: str, b: str) -> str:
    """The comparison of two ensembles of one drum (studies compare A B)."""
    path = compare.json_path(REPO / "studies" / "results", a, b)
    if not path.is_file():
        return f"(no comparison yet: studies compare {a} {b})"
    return compare.markdown(json.loads(path.read_text()))


def tts_markdown() -> str:
    """Time to solution of a full case per setting (benchkit/tts.py), from results.json and the
    dtkn60 ensemble study's verdicts."""
    data = json.loads(RESULTS.read_text())
    settings = [(x.fraction, x.kn_factor) for x in load_study("dtkn60").settings]
    body = tts.markdown(data["rows"], REPO / "studies" / "results" / "dtkn60", settings)
    return body + "\n\n" + caption(data, ["fullmpi", "scaling"])


def tts_default_markdown() -> str:
    """The cases' default row of the time-to-solution table (the README's cost lines)."""
    lines = tts_markdown().splitlines()
    rows = [ln for ln in lines[2:] if "cases' default" in ln]
    if not rows:
        raise ValueError("bench-tts has no row of the cases' default setting")
    return "\n".join(lines[:2] + rows + [ln for ln in lines if ln.startswith("*Measured")])


def _nonzero(rows: list[Row]) -> list[Row]:
    """Rows of the quantities that are non-zero in at least one scene."""
    keep = {str(r["quantity"]) for r in rows if r["value"]}
    return [r for r in rows if str(r["quantity"]) in keep]


def _scene_short(s: str) -> str:
    return s.replace("full drum, ", "").replace(" (paper)", "")


TABLES: dict[str, Callable[[], str]] = {
    "bench-models-ratio": bench_table(
        "models", lambda rs: pivot(rs, " / ", first="ratio (wall time, paired median)")
    ),
    "bench-models-time": bench_table("models", lambda rs: pivot(rs, "loop time", first="variant")),
    "bench-callgrind-ratio": bench_table(
        "callgrind", lambda rs: pivot(rs, r"^(?!tune).* / ", first="ratio (instructions)")
    ),
    "bench-callgrind-step": bench_table(
        "callgrind", lambda rs: pivot(rs, "instructions/step", first="variant")
    ),
    "bench-callgrind-tune": bench_table("callgrind", lambda rs: listing(rs, "^tune")),
    "bench-tune": bench_table("tune", listing),
    "bench-mpi": bench_table(
        "mpi", lambda rs: pivot(rs, "speedup", first="1 → 2 ranks (paired median)")
    ),
    "bench-mpiwork": bench_table(
        "mpiwork", lambda rs: pivot(rs, ".", first="per-rank work (instructions)")
    ),
    "bench-full": bench_table("full", listing),
    "bench-fullcg": bench_table(
        "fullcg", lambda rs: pivot(_nonzero(rs), ".", first="inclusive share")
    ),
    "bench-fullmpi": bench_table("fullmpi", listing),
    "bench-fullmpiwork": bench_table(
        "fullmpiwork", lambda rs: pivot(rs, ".", first="work model against callgrind")
    ),
    "bench-scaling": bench_table(
        "scaling", lambda rs: pivot(rs, ".", _scaling_cell, "ranks, grid", _scene_short)
    ),
    "bench-fullpost": bench_table("fullpost", listing),
    "bench-lammps": bench_table("lammps", listing),
    "bench-commands": bench_table("commands", listing),
    "fullpost-disk": bench_table("fullpost", lambda rs: listing(rs, "disk|frame, gzip")),
    "bench-tts": tts_markdown,
    "bench-tts-default": tts_default_markdown,
    "bench-duration": lambda: duration(json.loads(RESULTS.read_text())),
    "ladder-dry": lambda: ladder_markdown(FIGURES / "accuracy_ladder.csv"),
    "ladder-wet": lambda: ladder_markdown(FIGURES / "accuracy_ladder_wet.csv"),
    "ensemble-dtkn60-dry": lambda: ensemble_markdown("dtkn60", "dry"),
    "ensemble-dtkn60-wet": lambda: ensemble_markdown("dtkn60", "wet"),
    "findings-dtkn60-f0.1_k1": lambda: findings_markdown("dtkn60", "f0.1_k1"),
    "findings-findings40-f0.1_k1": lambda: findings_markdown("findings40", "f0.1_k1"),
    "findings-findings60-f0.2_k1": lambda: findings_markdown("findings60", "f0.2_k1"),
    "findings-medium-f0.2_k1": lambda: findings_markdown("medium", "f0.2_k1"),
    "findings-trend": trend_markdown,
    "compare-findings60-fill60": lambda: compare_markdown("findings60", "fill60"),
    "compare-mig60_off-mig60_on": lambda: compare_markdown("mig60_off", "mig60_on"),
    "liquid-mig60_on": lambda: liquid_markdown("mig60_on", "f0.2_k1"),
}


def liquid_markdown(study: str, setting: str) -> str:
    """Where the liquid sits at the end of a study's wet members (studies liquid)."""
    path = REPO / "studies" / "results" / study / f"liquid_{setting}" / "liquid.csv"
    if not path.is_file():
        return f"(no liquid distribution yet: studies liquid {study})"
    with open(path, newline="") as fh:
        rows = {(r["species"], r["ring"]): r for r in csv.DictReader(fh)}

    def cell(sp: str, ring: str, key: str) -> str:
        r = rows[sp, ring]
        c0 = float(r["c_0"])
        if not r[key]:
            return "—"
        lo, hi = r[f"{key}_low"], r[f"{key}_high"]
        ci = f" [{float(lo) / c0:.2f}, {float(hi) / c0:.2f}]" if lo and hi else ""
        return f"{float(r[key]) / c0:.2f}{ci}"

    rings = [k for sp, k in rows if sp == "both"]
    head = "| ring r / R | beads (mean) | small: held / c₀ | large: held / c₀ | all: held / c₀ |"
    head += " small: film / c₀ | large: film / c₀ |"
    lines = [head, "|---|---|---|---|---|---|---|"]
    for k in rings:
        r = rows["both", k]
        name = "whole bed" if k == "all" else f"{float(r['r_in/R']):.1f}–{float(r['r_out/R']):.1f}"
        lines.append(
            f"| {name} | {float(r['particles']):.0f} | {cell('small', k, 'held_content')} | "
            f"{cell('large', k, 'held_content')} | {cell('both', k, 'held_content')} | "
            f"{cell('small', k, 'film_content')} | {cell('large', k, 'film_content')} |"
        )
    members = rows["both", "all"]["members"]
    lines.append("")
    lines.append(
        f"*{study}: the last frame of {members} wet members; mean over the members and its 95 % "
        f"interval (Student t); `studies liquid {study}`.*"
    )
    return "\n".join(lines)


def doc_files() -> list[Path]:
    return sorted({p for pat in DOCS for p in REPO.glob(pat)})


def render(text: str, cache: dict[str, str]) -> str:
    def one(m: re.Match) -> str:
        name = m.group("name")
        if name not in TABLES:
            raise SystemExit(f"tables.py: unknown table {name!r}; known: {', '.join(TABLES)}")
        if name not in cache:
            cache[name] = TABLES[name]()
        return m.group(1) + cache[name] + "\n" + m.group(4)

    return REGION.sub(one, text)


def stale(files: Optional[list[Path]] = None) -> list[Path]:
    """Docs whose generated regions differ from what the committed results give."""
    cache: dict[str, str] = {}
    return [p for p in (files or doc_files()) if render(p.read_text(), cache) != p.read_text()]


def main(argv: Optional[list[str]] = None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument(
        "--check", action="store_true", help="change nothing; exit 1 if a region is stale"
    )
    ap.add_argument("--print", metavar="NAME", choices=sorted(TABLES), help="print one table")
    args = ap.parse_args(argv)
    if args.print:
        print(TABLES[args.print]())
        return 0
    if args.check:
        bad = stale()
        for f in bad:
            print(
                f"{f.relative_to(REPO)}: generated table differs from the results; "
                "run benchmarks/tables.py"
            )
        return 1 if bad else 0
    cache: dict[str, str] = {}
    for p in doc_files():
        new = render(p.read_text(), cache)
        if new != p.read_text():
            p.write_text(new)
            print(f"rewrote {p.relative_to(REPO)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
