"""Two ensembles of the same drum that differ in one choice (a study's `vars`, such as the fill
reading `paper_counts`): per case, every measure of `trend` for A and B, the difference B - A
with its 95 % interval, and the verdict.

Inputs are the findings folders of the two studies (`studies findings`), read by
trend.case_row. Steady S: the ensemble plateaus of plateaus.csv (mean, SE and degrees of
freedom; one member: its time average). The other measures: the member values, mean ± SE over
the members (k - 1 degrees of freedom). B - A, its SE sqrt(SE_A^2 + SE_B^2), Welch-Satterthwaite
degrees of freedom and the Student t interval are drumpost.significance.compare for the steady S
and Welch's test of the member values (drumpost.stats.welch) for the others; "resolved" when
the interval excludes 0, "not resolved" otherwise. The fill each ensemble reached (member.json
`fill_reached`, the bed's volume share of the drum) and the members' pattern classes stand
beside them. The two studies must agree in drum, revolutions, setting and seeds; what else
differs (vars, frozen commit, binary) is listed, and an ensemble with fewer members than the
study's seeds is noted. The studies' members share insertion seeds; Welch treats the two
ensembles as independent, which can only widen the interval.

Outputs: studies/results/compare/<A>_vs_<B>.json (rows, setup, command) and the
figure docs/figures/compare_<A>_vs_<B>.png (mean S(t) ± SE of both, dry and wet); the table is
in docs/findings.md (benchmarks/tables.py, region compare-<A>-<B>).
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from drumpost.atomic import write_text_atomic
from drumpost.significance import Estimate, compare, ensemble_mean
from drumpost.stats import welch

from .config import Setting, Study
from .findings import out_dir
from .member import read_result
from .trend import CASES, Source, TrendError, case_row, json_ready, parse_source, pm, read_csv

# (key of trend.case_row, label in the table); steady S first
MEASURES: tuple[tuple[str, str], ...] = (
    ("S_ss [-]", "steady S"),
    ("t_ss [rev]", "time to steady state [rev]"),
    ("fast-fall share [-]", "share of the drop in the fast stage"),
    ("mode amplitude [-]", "angular-mode amplitude"),
    ("core contrast [-]", "core contrast"),
    ("coordination number [-]", "coordination number"),
    ("share above mean [-]", "contacts above the mean force"),
    ("mean contact force [m_s g]", "mean contact force [m_s g]"),
    ("bridges per particle [-]", "bridges per particle"),
    ("mean bridge force [m_s g]", "mean bridge force [m_s g]"),
    ("bridge / contact force [-]", "bridge / contact force"),
)
SAME = ("preset", "D", "revolutions", "seed_pairs", "cell")


def _plateau(src: Source, case: str, results: Path) -> tuple[Estimate, list[str]]:
    """The case's ensemble plateau of plateaus.csv and its flags (not steady, a warning)."""
    folder = out_dir(results / src.study.name, src.setting)
    row = {r["label"]: r for r in read_csv(folder, "plateaus.csv", src)}[case]
    try:
        mean, se, dof = float(row["mean"]), float(row["se"]), float(row["dof"])
    except ValueError:
        msg = f"{folder / 'plateaus.csv'}: {case} has no plateau (mean, se, dof)"
        raise TrendError(msg) from None
    if not (math.isfinite(mean) and se >= 0 and dof > 0):
        raise TrendError(f"{folder / 'plateaus.csv'}: {case} plateau {mean} ± {se} (dof {dof})")
    flags = [] if row["steady_reached"] == "True" else [f"{src.study.name}: not steady"]
    if row.get("warning"):
        flags.append(f"{src.study.name}: {row['warning']}")
    return Estimate(mean, se, dof, int(row["members"]), row["kind"]), flags


def _estimate(row: dict, key: str) -> Estimate | None:
    values = _values(row, key)
    return ensemble_mean(values) if len(values) >= 2 else None


def _finished(study: Study, setting: Setting, case: str | None, results: Path) -> list[dict]:
    """member.json of the study's finished members of `setting` (and `case`, None: all)."""
    mine = [m for m in study.members(case) if m.setting == setting]
    return [r for m in mine if (r := read_result(results / study.name / m.name)) is not None]


def _fill(src: Source, case: str, results: Path) -> float:
    got = _finished(src.study, src.setting, case, results)
    fills = [float(r["fill_reached"]) for r in got if r.get("fill_reached") is not None]
    return float(np.mean(fills)) if fills else math.nan


def _measure(
    name: str,
    label: str,
    a: Estimate | None,
    b: Estimate | None,
    flags: list[str] | None = None,
    values: tuple[list[float], list[float]] | None = None,
) -> dict:
    """One measure of A and B and B - A: Welch's test of the member values (drumpost.stats.welch)
    when `values` are given, else the comparison of the two estimates (the steady S)."""
    out = {"measure": name, "label": label, "A": None, "B": None, "difference": None}
    for side, e in (("A", a), ("B", b)):
        if e is not None:
            out[side] = {"mean": e.mean, "se": e.se, "dof": e.dof, "n": e.n}
    if a is None or b is None:
        out["verdict"] = "n/a (fewer than 2 members with a value)"
        return out
    if values is not None:
        w = welch(values[1], values[0])
        diff, se, dof, low, high = w.difference, w.se, w.dof, w.low, w.high
    else:
        c = compare(b, a)
        diff, se, dof, low, high = c.difference, c.se, c.dof, c.low, c.high
    out["difference"] = {"mean": diff, "se": se, "dof": dof, "low": low, "high": high}
    resolved = high < 0 or low > 0
    out["verdict"] = ("resolved" if resolved else "not resolved") + (
        f" ({'; '.join(flags)})" if flags else ""
    )
    return out


def _values(row: dict, key: str) -> list[float]:
    return [v for v in row["member values"].get(key, []) if math.isfinite(v)]


def case_rows(a: Source, b: Source, case: str, results: Path) -> dict:
    """Fill, patterns and every measure of A and B for one case."""
    ra, rb = case_row(a, case, results), case_row(b, case, results)
    (pa, fa), (pb, fb) = _plateau(a, case, results), _plateau(b, case, results)
    if pa.kind != pb.kind:
        raise TrendError(
            f"{case}: the steady S of {a.spec} is of kind '{pa.kind}', of {b.spec} '{pb.kind}': "
            "their SEs measure different things (compare ensembles with ensembles)"
        )
    rows = [_measure(*MEASURES[0], pa, pb, fa + fb)]
    for key, label in MEASURES[1:]:
        if "bridge" in key and case != "wet":
            continue
        rows.append(
            _measure(
                key,
                label,
                _estimate(ra, key),
                _estimate(rb, key),
                values=(_values(ra, key), _values(rb, key)),
            )  # fmt: skip
        )
    return {
        "case": case,
        "fill": [_fill(a, case, results), _fill(b, case, results)],
        "members": [ra["members"], rb["members"]],
        "patterns": [ra["patterns"], rb["patterns"]],
        "measures": rows,
    }


def _setup(a: Source, b: Source, results: Path) -> dict:
    """Refuses two different drums, revolutions, seeds or settings; lists what else differs."""
    bad = [k for k in SAME if getattr(a.study, k) != getattr(b.study, k)]
    bad += ["setting"] if a.setting != b.setting else []
    if bad:
        raise TrendError(
            f"{a.spec} and {b.spec} differ in {', '.join(bad)}: compare needs the same drum, "
            "revolutions, setting and seeds (use `trend` across drum sizes)"
        )
    shas = [
        sorted({r.get("binary_sha256", "?") for r in _finished(s.study, s.setting, None, results)})
        for s in (a, b)
    ]
    return {"vars": [a.study.vars, b.study.vars], "frozen": [a.study.frozen, b.study.frozen],
            "binary_sha256": shas}  # fmt: skip


def build(spec_a: str, spec_b: str, config: Path, results: Path) -> dict:
    a, b = parse_source(spec_a, config), parse_source(spec_b, config)
    if a.study.name == b.study.name:
        raise TrendError(f"compare needs two studies, got {a.study.name} twice")
    setup = _setup(a, b, results)
    cases = [c for c in CASES if c in a.study.cases and c in b.study.cases]
    rows = [case_rows(a, b, c, results) for c in cases]
    n_seeds = len(a.study.seed_pairs)
    partial = [
        f"{s} {c['case']}: {n} of {n_seeds} members"
        for c in rows
        for s, n in zip((a.spec, b.spec), c["members"])
        if n != n_seeds
    ]
    return {
        "command": f"studies compare {a.spec} {b.spec}",
        "A": a.spec,
        "B": b.spec,
        "D [mm]": 1000.0 * a.study.D,
        "revolutions": a.study.revolutions,
        "setting": a.setting.name,
        "setup": setup,
        "cases": rows,
        "notes": [f"partial ensemble: {p}" for p in partial],
    }


def _cell(side: dict | None) -> str:
    return "n/a" if side is None else f"{pm(side['mean'], side['se'])} ({side['n']})"


def _difference(m: dict) -> str:
    d = m["difference"]
    if d is None:
        return "n/a"
    return f"{pm(d['mean'], d['se'])} [{d['low']:+.3g}, {d['high']:+.3g}]"


def _vars(v: dict) -> str:
    return ", ".join(f"{k} = {x}" for k, x in v.items()) or "none"


def _provenance(doc: dict) -> str:
    """Which vars, frozen commits and binaries the two studies ran with."""
    (va, vb), (fa, fb) = doc["setup"]["vars"], doc["setup"]["frozen"]
    sa, sb = doc["setup"]["binary_sha256"]
    text = f"vars {_vars(va)} against {_vars(vb)}"
    if fa != fb:
        text += f"; frozen commits {fa} against {fb}"
    if not sa or not sb:
        return text + "; binary unknown (no finished member)"
    if sa == sb:
        return text + "; the same binary"
    short = [", ".join(x[:12] for x in s) for s in (sa, sb)]
    return text + f"; binaries of different sha256 ({short[0]} / {short[1]})"


def markdown(doc: dict) -> str:
    a, b = doc["A"], doc["B"]
    head = f"| case | measure | {a} (members) | {b} (members) | {b} − {a}, 95 % CI | verdict |"
    lines = [head, "|---|---|---|---|---|---|"]
    for c in doc["cases"]:
        fa, fb = (f"{f:.3f}" if f is not None and math.isfinite(f) else "n/a" for f in c["fill"])
        lines.append(f"| {c['case']} | fill reached | {fa} | {fb} | | |")
        pa, pb = c["patterns"]
        lines.append(f"| {c['case']} | pattern classes | {pa} | {pb} | | |")
        for m in c["measures"]:
            lines.append(
                f"| {c['case']} | {m['label']} | {_cell(m['A'])} | {_cell(m['B'])} | "
                f"{_difference(m)} | {m['verdict']} |"
            )
    notes = [f"- {n[0].upper()}{n[1:]}." for n in doc.get("notes", [])]
    tail = (
        f"*{doc['D [mm]']:g} mm drum, {doc['revolutions']:g} revolutions, setting "
        f"{doc['setting']}; {_provenance(doc)}; mean ± SE over the members (steady S: the "
        f"plateau's SE); `{doc['command']}`.*"
    )
    return "\n".join([*lines, "", *(notes + [""] if notes else []), tail])


def _curve(results: Path, src: Source, case: str) -> np.ndarray | None:
    path = results / src.study.name / f"{case}_S_mean.csv"
    if not path.is_file():
        return None
    key = src.setting.name
    with open(path, newline="") as fh:
        rows = [r for r in csv.DictReader(fh) if r.get(f"{key}_mean")]
    return np.array([[float(r["revolutions"]), float(r[f"{key}_mean"]), float(r[f"{key}_se"])]
                     for r in rows])  # fmt: skip


def figure(doc: dict, config: Path, results: Path, path: Path) -> None:
    """Mean S(t) ± SE of A and B, one panel per case."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    srcs = [parse_source(doc["A"], config), parse_source(doc["B"], config)]
    cases = [c["case"] for c in doc["cases"]]
    width = max(6.4, 5.2 * len(cases))
    fig, axes = plt.subplots(1, len(cases), figsize=(width, 4.4), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, c in zip(axes, doc["cases"]):
        case = c["case"]
        for src, fill, colour in zip(srcs, c["fill"], ("#1f5fa8", "#d2691e")):
            cur = _curve(results, src, case)
            if cur is None:
                continue
            label = f"{src.study.name} (vars: {_vars(src.study.vars)}; fill {fill:.3f})"
            ax.plot(cur[:, 0], cur[:, 1], color=colour, lw=1.6, label=label)
            ax.fill_between(cur[:, 0], cur[:, 1] - cur[:, 2], cur[:, 1] + cur[:, 2],
                            color=colour, alpha=0.25, lw=0)  # fmt: skip
        ax.set_title(f"{case}, {doc['D [mm]']:g} mm drum")
        ax.set_xlabel("revolutions")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("segregation index S (mean ± SE)")
    handles, labels = axes[0].get_legend_handles_labels()
    if handles:  # below the panels: the labels name the studies' variables
        fig.legend(handles, labels, loc="lower center", frameon=False, fontsize=8)
    fig.tight_layout(rect=(0.0, 0.12, 1.0, 1.0))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def json_path(results: Path, spec_a: str, spec_b: str) -> Path:
    """<results>/compare/<A>_vs_<B>.json (':' of STUDY:SETTING as '-')."""
    return results / "compare" / f"{spec_a}_vs_{spec_b}.json".replace(":", "-")


def run(spec_a: str, spec_b: str, config: Path, results: Path, fig: Path | None) -> dict:
    doc = build(spec_a, spec_b, config, results)
    out = json_path(results, doc["A"], doc["B"])
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out, json.dumps(json_ready(doc), indent=1, ensure_ascii=False) + "\n")
    doc["json"] = str(out)
    if fig is not None:
        figure(doc, config, results, fig)
    return doc
