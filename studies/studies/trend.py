"""The paper's measures against drum size: one row per study x case from the study's findings
folder (`studies findings`), and the weighted fits over the scales that predict the paper's
500 mm drum where the scales allow it.

Per case and scale: steady S ± SE and its window (plateaus.csv: the SE of the ensemble mean, or
for one member the SE of its time average); time to steady state = start of each member's own
steady window (members.csv `window`), mean ± SE over the members that reached it; the share of
the drop S_0 - S_ss removed in the fast stage (members.csv `fast_share`); the pattern classes
(members.csv `pattern`); dominant angular-mode amplitude and core contrast over the
members with a pattern.csv row; coordination number, share of contacts above the mean force,
mean and max contact force in units of the small bead's weight m_s g, and for wet bridges per
particle, the mean bridge force (m_s g) and mean bridge force / mean contact force
(force_stats.csv; bridge measures only from complete bridge lists). Member-spread SEs of a
single member are NaN ("n/a").

Scale fits (studies.scalefit, one rule for every measure): steady S dry and wet, their gap
S_wet - S_dry, the time to steady state and the core contrast per case and wet - dry, each a
weighted line y = a + b d_large / D over the ensemble scales (the alternative y = a + b ln D
beside it), the 95 % interval at 500 mm from >= 3 consistent scales, and the backtests: each
scale above two ensemble scales predicted from the smaller ones and compared with its
measurement. A scale of one run per case stays out of the fits and is named.

Outputs: trend.csv (one row per study x case, each column named with its unit),
trend_fit.csv (the fits), trend_backtest.csv (the backtests) and trend.json (the rows, the fits,
the backtests, notes and the command) in studies/results/trend/, the
figure docs/figures/scale_trend.png; docs/findings.md shows the table (benchmarks/tables.py,
region findings-trend).
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from drumpost.atomic import atomic_open, atomic_path, write_text_atomic
from drumpost.errors import DrumpostError
from drumpost.plateau import PlateauWindow
from drumpost.stats import mean_se

from .casevars import case_float
from .config import Setting, Study, load_study
from .findings import out_dir
from .scalefit import CHOSEN, MEASURES, MODELS, TARGET_D, model_x, scale_fits

CASES = ("dry", "wet")

# (key, meaning) of every column of trend.csv and the rows of trend.json; the unit in brackets
COLUMNS: tuple[tuple[str, str], ...] = (
    ("study", "study of studies/ensemble_studies.toml"),
    ("setting", "dt / t_crit and k_n factor of the members"),
    ("case", "dry or wet"),
    ("D [mm]", "drum diameter"),
    ("revolutions [rev]", "rotation phase of every member"),
    ("members", "members of the ensemble"),
    ("S_ss [-]", "steady segregation index (plateaus.csv mean)"),
    (
        "S_ss SE [-]",
        "its standard error (ensemble: member spread / sqrt(k); one member: time average)",
    ),
    ("S_ss SE kind", "ensemble or time average"),
    ("S_ss steady", "the stage rule's steady state reached (False: S may still drift)"),
    ("S_ss window start [rev]", "start of the ensemble's steady window"),
    ("S_ss window end [rev]", "end of the steady window"),
    ("S_ss window [frames]", "frames in the steady window"),
    ("t_ss [rev]", "time to steady state: start of each member's steady window, mean"),
    ("t_ss SE [rev]", "its standard error over members"),
    ("t_ss members", "members that reached steady state"),
    ("fast-fall share [-]", "share of the drop S_0 - S_ss removed in the fast stage, mean"),
    ("fast-fall share SE [-]", "its standard error over members"),
    ("patterns", "final pattern classes of the members (unclassified: no pattern measurable)"),
    ("pattern members", "members with a pattern measurement"),
    ("mode amplitude [-]", "dominant angular-mode amplitude of the large fraction, mean"),
    ("mode amplitude SE [-]", "its standard error over members"),
    ("core contrast [-]", "core contrast of the large fraction, mean"),
    ("core contrast SE [-]", "its standard error over members"),
    ("force members", "members with force statistics (last pair frame)"),
    ("coordination number [-]", "contacts per particle x 2, mean"),
    ("coordination number SE [-]", "its standard error over members"),
    ("share above mean [-]", "share of contacts with a force above the mean contact force"),
    ("share above mean SE [-]", "its standard error over members"),
    ("mean contact force [m_s g]", "mean contact force / small bead weight"),
    ("mean contact force SE [m_s g]", "its standard error over members"),
    ("max contact force [m_s g]", "largest contact force / small bead weight, mean"),
    ("max contact force SE [m_s g]", "its standard error over members"),
    ("bridge members", "wet members with a complete bridge list"),
    ("bridges per particle [-]", "liquid bridges per particle x 2, mean"),
    ("bridges per particle SE [-]", "its standard error over members"),
    ("mean bridge force [m_s g]", "mean liquid-bridge force / small bead weight, mean"),
    ("mean bridge force SE [m_s g]", "its standard error over members"),
    ("bridge / contact force [-]", "mean bridge force / mean contact force, mean over members"),
    ("bridge / contact force SE [-]", "its standard error over members"),
    ("m_s g [N]", "small bead weight: density pi/6 d_small^3 gravity of the cases"),
    ("d_large [mm]", "large bead diameter of the cases (the scale models' d_large / D)"),
)


class TrendError(ValueError):
    """A findings input is missing or malformed (one line, naming the command that makes it)."""


@dataclass(frozen=True)
class Source:
    study: Study
    setting: Setting
    explicit: bool  # the setting was given as STUDY:SETTING

    @property
    def spec(self) -> str:
        return f"{self.study.name}:{self.setting.name}" if self.explicit else self.study.name

    @property
    def remedy(self) -> str:
        s = self.setting
        return (
            f"make it with `studies findings {self.study.name} "
            f"--setting {s.fraction:g} {s.kn_factor:g}`"
        )


def parse_source(text: str, config: Path) -> Source:
    """STUDY or STUDY:SETTING (a setting name such as f0.1_k1; default the study's first)."""
    name, _, setting = text.partition(":")
    study = load_study(name, config)
    if not setting:
        return Source(study, study.reference, False)
    found = [s for s in study.settings if s.name == setting]
    if not found:
        raise TrendError(
            f"{text}: {setting!r} is not a setting of {name} "
            f"(settings: {', '.join(s.name for s in study.settings)})"
        )
    return Source(study, found[0], True)


def case_value(study: Study, name: str) -> float:
    """A case variable of the study: its vars, else the case files (studies.casevars, the
    study's preset first)."""
    return float(study.vars[name]) if name in study.vars else case_float(name, study.preset)


def small_weight(study: Study) -> float:
    """m_s g [N] of the study's cases: density pi/6 d_small^3 gravity (:func:`case_value`)."""
    v = {k: case_value(study, k) for k in ("d_small", "density", "gravity")}
    return v["density"] * math.pi / 6.0 * v["d_small"] ** 3 * v["gravity"]


def read_csv(folder: Path, name: str, src: Source) -> list[dict]:
    path = folder / name
    if not path.is_file():
        raise TrendError(f"{path}: missing; {src.remedy}")
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _num(text: str | None) -> float:
    return float(text) if text not in (None, "") else math.nan


def window_start(text: str) -> tuple[float, bool]:
    """(start, steady reached) of a window such as '1.47-1.97 (16 frames)'; NaN for '' / '-'."""
    if text in ("", "-"):
        return math.nan, False
    try:
        w = PlateauWindow.parse(text)
    except DrumpostError as e:
        raise TrendError(f"{e} (drumpost members.csv)") from None
    return w.start, w.steady_reached


def _se_key(key: str) -> str:
    """The SE column of a measure: 't_ss [rev]' -> 't_ss SE [rev]'."""
    name, bracket, unit = key.partition(" [")
    return f"{name} SE{bracket}{unit}"


def _members(folder: Path, src: Source, case: str, plateau: dict) -> tuple[list[dict], set]:
    """The case's members (steady start, steady reached, pattern class) and their labels.
    members.csv lists them; an ensemble of one (no members.csv when every group has one member)
    is its plateaus.csv row, its pattern the pattern.csv row of one of the case's member names."""
    if int(plateau["members"]) == 1 and not (folder / "members.csv").is_file():
        names = {m.name for m in src.study.members(case) if m.setting == src.setting}
        pattern = folder / "pattern.csv"
        pats = (
            [r for r in read_csv(folder, "pattern.csv", src) if r["label"] in names]
            if (pattern.is_file())
            else []
        )
        if len(pats) > 1:
            raise TrendError(f"{pattern}: {len(pats)} {case} rows for one member; {src.remedy}")
        one = {
            "start": _num(plateau["window_start"]),
            "reached": plateau["steady_reached"] == "True",
            "pattern": pats[0]["pattern"] if pats else "-",
            "fast_share": math.nan,  # members.csv only
        }
        return [one], names
    rows = [r for r in read_csv(folder, "members.csv", src) if r["group"] == case]
    if len(rows) != int(plateau["members"]):
        raise TrendError(
            f"{folder / 'members.csv'}: {len(rows)} {case} members, plateaus.csv says "
            f"{plateau['members']}; {src.remedy}"
        )
    out = []
    for r in rows:
        try:
            start, reached = window_start(r["window"])
        except TrendError as e:
            raise TrendError(f"{folder / 'members.csv'}: {r['member']}: {e}") from None
        fast = _num(r.get("fast_share"))
        out.append(
            {"start": start, "reached": reached, "pattern": r["pattern"], "fast_share": fast}
        )
    return out, {r["member"] for r in rows}


def _pm_columns(row: dict, key: str, values: list[float]) -> None:
    """row[key] = mean, row[its SE key] = SE over the members (drumpost.stats.mean_se), the
    values kept."""
    row[key], row[_se_key(key)] = mean_se(values)
    row.setdefault("member values", {})[key] = [float(v) for v in values]


def _pattern_columns(row: dict, members: list[dict], names: set, pattern: list[dict]) -> None:
    kinds = [m["pattern"] for m in members]
    counts = [
        f"{'unclassified' if k == '-' else k} {kinds.count(k)}/{len(kinds)}"
        for k in dict.fromkeys(kinds)
    ]
    row["patterns"] = ", ".join(counts)
    rows = [p for p in pattern if p["label"] in names]
    row["pattern members"] = len(rows)
    _pm_columns(row, "mode amplitude [-]", [_num(p["dominant_amplitude"]) for p in rows])
    _pm_columns(row, "core contrast [-]", [_num(p["core_contrast"]) for p in rows])


def _force_columns(row: dict, case: str, names: set, forces: list[dict], weight: float) -> None:
    rows = [f for f in forces if f["label"] in names]
    row["force members"] = len(rows)
    _pm_columns(row, "coordination number [-]", [_num(f["coordination_number"]) for f in rows])
    _pm_columns(row, "share above mean [-]", [_num(f["share_contacts_above_mean"]) for f in rows])
    _pm_columns(
        row, "mean contact force [m_s g]", [_num(f["mean_contact_force"]) / weight for f in rows]
    )
    _pm_columns(
        row, "max contact force [m_s g]", [_num(f["max_contact_force"]) / weight for f in rows]
    )
    wet = [f for f in rows if case == "wet" and f.get("bridges_complete") == "True"]
    row["bridge members"] = len(wet) if case == "wet" else 0
    _pm_columns(row, "bridges per particle [-]", [_num(f["bridges_per_particle"]) for f in wet])
    _pm_columns(
        row, "mean bridge force [m_s g]", [_num(f["mean_bridge_force"]) / weight for f in wet]
    )
    _pm_columns(
        row,
        "bridge / contact force [-]",
        [_num(f["mean_bridge_force"]) / _num(f["mean_contact_force"]) for f in wet],
    )


def case_row(src: Source, case: str, results: Path) -> dict:
    """The measures of one case of one study's findings folder."""
    folder = out_dir(results / src.study.name, src.setting)
    if not folder.is_dir():
        raise TrendError(f"{folder}: no findings folder; {src.remedy}")
    plateaus = {r["label"]: r for r in read_csv(folder, "plateaus.csv", src)}
    if case not in plateaus:
        raise TrendError(f"{folder / 'plateaus.csv'}: no {case} row; {src.remedy}")
    p = plateaus[case]
    members, names = _members(folder, src, case, p)
    pattern = read_csv(folder, "pattern.csv", src) if (folder / "pattern.csv").is_file() else []
    row: dict = {"study": src.study.name, "setting": src.setting.name, "case": case}
    row["D [mm]"] = 1000.0 * src.study.D
    row["revolutions [rev]"] = src.study.revolutions
    row["members"] = int(p["members"])
    row["S_ss [-]"], row["S_ss SE [-]"] = _num(p["mean"]), _num(p["se"])
    row["S_ss SE kind"] = p["kind"] or "-"
    row["S_ss steady"] = p["steady_reached"] == "True"
    row["S_ss window start [rev]"] = _num(p["window_start"])
    row["S_ss window end [rev]"] = _num(p["window_end"])
    row["S_ss window [frames]"] = int(_num(p["window_frames"])) if p["window_frames"] else 0
    reached = [m["start"] for m in members if m["reached"]]
    _pm_columns(row, "t_ss [rev]", reached)
    row["t_ss members"] = len(reached)
    _pm_columns(row, "fast-fall share [-]", [m["fast_share"] for m in members])
    _pattern_columns(row, members, names, pattern)
    weight = small_weight(src.study)
    _force_columns(row, case, names, read_csv(folder, "force_stats.csv", src), weight)
    row["m_s g [N]"] = weight
    row["d_large [mm]"] = 1000.0 * case_value(src.study, "d_large")
    return {**{k: row[k] for k, _ in COLUMNS}, "member values": row["member values"]}


def _notes(rows: list[dict]) -> list[str]:
    """What the reader must know to compare the scales: other run lengths or settings, missing
    measures."""
    notes = []
    for key, what in (("revolutions [rev]", "revolutions"), ("setting", "settings")):
        by = {r["D [mm]"]: r[key] for r in rows}
        if len(set(by.values())) > 1:
            listed = ", ".join(
                f"{d:g} mm: {v:g}" if isinstance(v, float) else f"{d:g} mm: {v}"
                for d, v in sorted(by.items())
            )
            notes.append(f"the scales differ in {what} ({listed})")
    for r in rows:
        if r["force members"] == 0:
            notes.append(
                f"{r['case']} {r['D [mm]']:g} mm ({r['study']}): no force statistics "
                "(force_stats.csv has no row of its members)"
            )
    return notes


def json_ready(value):
    """JSON value: NaN as null."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, list):
        return [json_ready(v) for v in value]
    return value


def build(specs: list[str], config: Path, results: Path) -> dict:
    """Rows, verdicts and notes of the inputs STUDY[:SETTING]."""
    sources = [parse_source(s, config) for s in specs]
    seen = [s.spec for s in sources]
    if len(set(seen)) != len(seen):
        raise TrendError(f"inputs repeat a study and setting: {' '.join(specs)}")
    rows = [case_row(s, c, results) for s in sources for c in CASES if c in s.study.cases]
    return {
        "command": "studies trend " + " ".join(seen),
        "inputs": [
            {
                "study": s.study.name,
                "setting": s.setting.name,
                "folder": str(out_dir(Path(s.study.name), s.setting)),
            }
            for s in sources
        ],
        "columns": dict(COLUMNS),
        "rows": rows,
        "scale fits": scale_fits(rows),
        "notes": _notes(rows),
    }


# (column of trend_fit.csv, key of a fit of trend.json "scale fits")
FIT_COLUMNS = (
    ("measure", "measure"), ("model", "model"), ("scales [mm]", "scales [mm]"),
    ("points", "points"), ("allowed", "allowed"), ("a", "intercept"), ("a SE", "intercept_se"),
    ("b", "slope"), ("b SE", "slope_se"), ("chi2", "chi2"), ("dof", "dof"),
    ("p", "p_value"), ("q975", "q975"), ("at 500 mm", "prediction"),
    ("at 500 mm SE", "prediction_se"), ("95 % low", "ci95_low"), ("95 % high", "ci95_high"),
    ("sentence", "sentence"), ("left out", "left out"),
)  # fmt: skip
# (column of trend_backtest.csv, key of a backtest of trend.json "scale fits")
BACKTEST_COLUMNS = (
    ("measure", "measure"), ("model", "model"), ("target [mm]", "target [mm]"),
    ("target study", "target study"), ("target one run", "one_run"), ("from [mm]", "from [mm]"),
    ("points", "points"), ("dof", "dof"), ("q975", "q975"), ("predicted", "predicted"),
    ("predicted SE", "predicted_se"), ("measured", "measured"), ("measured SE", "measured_se"),
    ("difference", "difference"), ("difference SE", "difference_se"), ("z", "z"),
    ("verdict", "verdict"),
)  # fmt: skip


def _csv_cell(v) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list):
        return "+".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v)
    return "" if v is None else str(v)


def _write_csv(path: Path, columns, rows: list[dict]) -> None:
    with atomic_open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow([c for c, _ in columns])
        for r in rows:
            w.writerow([_csv_cell(r.get(k)) for _, k in columns])


def write(doc: dict, out: Path) -> None:
    """trend.csv (the rows), trend_fit.csv (the fits), trend_backtest.csv (the backtests) and
    trend.json (everything) in out/."""
    out.mkdir(parents=True, exist_ok=True)
    keys = [k for k, _ in COLUMNS]
    with atomic_open(out / "trend.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, keys, lineterminator="\n")
        w.writeheader()
        for r in doc["rows"]:
            w.writerow(
                {k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items() if k in keys}
            )
    fits = doc["scale fits"]
    _write_csv(out / "trend_fit.csv", FIT_COLUMNS, fits["fits"])
    _write_csv(out / "trend_backtest.csv", BACKTEST_COLUMNS, fits["backtests"])
    text = json.dumps(json_ready(doc), indent=1, ensure_ascii=False)
    write_text_atomic(out / "trend.json", text + "\n")


def pm(mean: float | None, se: float | None) -> str:
    """'mean ± SE' with the SE to two significant digits and the mean to the same decimals;
    'n/a' for a missing value or SE."""
    if mean is None or not math.isfinite(mean):
        return "n/a"
    if se is None or not math.isfinite(se):
        return f"{mean:#.3g} ± n/a"
    if se == 0:
        return f"{mean:.4g} ± 0"
    dec = max(0, 1 - math.floor(math.log10(se)))
    return f"{mean:.{dec}f} ± {se:.{dec}f}"


def _cell(r: dict, key: str, n: str | None = None) -> str:
    text = pm(r[key], r[_se_key(key)])
    return f"{text} ({r[n]})" if n else text


_HEAD1 = (
    "D [mm]", "case", "study", "rev", "members", "steady S", "steady window [rev]",
    "time to steady [rev] (members)", "pattern classes", "mode amplitude (members)",
    "core contrast (members)",
)  # fmt: skip
_HEAD2 = (
    "D [mm]", "case", "force members", "coordination number", "contacts above mean force",
    "mean contact force [m_s g]", "max contact force [m_s g]", "bridges per particle (members)",
    "mean bridge / contact force (members)",
)  # fmt: skip


def _line(cells) -> str:
    return "| " + " | ".join(str(c) for c in cells) + " |"


def _table_rows(r: dict) -> tuple[str, str]:
    """The row of one study x case in each table."""
    start, end = r["S_ss window start [rev]"], r["S_ss window end [rev]"]
    win = f"{start:.3g}-{end:.3g}" if start is not None else "-"
    seg = (
        f"{r['D [mm]']:g}", r["case"], r["study"], f"{r['revolutions [rev]']:g}", r["members"],
        pm(r["S_ss [-]"], r["S_ss SE [-]"]), win, _cell(r, "t_ss [rev]", "t_ss members"),
        r["patterns"], _cell(r, "mode amplitude [-]", "pattern members"),
        _cell(r, "core contrast [-]", "pattern members"),
    )  # fmt: skip
    wet = r["case"] == "wet"
    force = (
        f"{r['D [mm]']:g}", r["case"], r["force members"], _cell(r, "coordination number [-]"),
        _cell(r, "share above mean [-]"), _cell(r, "mean contact force [m_s g]"),
        _cell(r, "max contact force [m_s g]"),
        _cell(r, "bridges per particle [-]", "bridge members") if wet else "-",
        _cell(r, "bridge / contact force [-]", "bridge members") if wet else "-",
    )  # fmt: skip
    return _line(seg), _line(force)


def _g(v: float | None, spec: str = ".3g") -> str:
    return "-" if v is None or not math.isfinite(v) else format(v, spec)


def _fit_lines(fits: dict) -> list[str]:
    """The fits' table: per measure the chosen model's row, then the alternative's."""
    head = (
        "measure", "model", "ensemble scales [mm]", "a", "b", "chi²/dof (p)",
        "at 500 mm [95 % interval]", "verdict",
    )  # fmt: skip
    out = [_line(head), _line(["---"] * len(head))]
    for v in fits["fits"]:
        fitted = v.get("slope") is not None
        chi = f"{v['chi2'] / v['dof']:.2f} ({v['p_value']:.2g})" if fitted else "-"
        pred = (
            f"{v['prediction']:.3g} [{v['ci95_low']:.3g}, {v['ci95_high']:.3g}]"
            if v["allowed"]
            else "-"
        )
        verdict = "predicted" if v["allowed"] else v["reason"]
        if v["allowed"] and not v["slope_resolved"]:
            verdict += ", slope not resolved"
        out.append(_line((
            v["label"], v["model"], ", ".join(f"{s:g}" for s in v["scales [mm]"]) or "none",
            pm(v.get("intercept"), v.get("intercept_se")) if fitted else "-",
            pm(v.get("slope"), v.get("slope_se")) if fitted else "-", chi, pred, verdict,
        )))  # fmt: skip
    return out


def _backtest_lines(fits: dict) -> list[str]:
    head = (
        "measure", "model", "target [mm] (study)", "from [mm]", "predicted ± SE (q)",
        "measured ± SE", "difference ± SE", "z", "verdict",
    )  # fmt: skip
    out = [_line(head), _line(["---"] * len(head))]
    for b in fits["backtests"]:
        has = b.get("predicted") is not None
        out.append(_line((
            b["label"], b["model"], f"{b['target [mm]']:g} ({b['target study']})",
            " + ".join(f"{s:g}" for s in b["from [mm]"]),
            f"{pm(b['predicted'], b['predicted_se'])} ({b['q975']:.3g})" if has else "-",
            pm(b["measured"], b["measured_se"]),
            pm(b["difference"], b["difference_se"]) if has else "-",
            _g(b.get("z"), "+.2f"), b["verdict"],
        )))  # fmt: skip
    return out


def _left_out(fits: dict) -> list[str]:
    """The scales left out of the fits, once per measure."""
    seen: dict[str, str] = {}
    for v in fits["fits"]:
        if v.get("left out"):
            seen.setdefault(v["label"], ", ".join(v["left out"]))
    return [f"- {label}: {text}." for label, text in seen.items()]


def markdown(doc: dict) -> str:
    """Two tables (segregation and pattern; forces) of trend.json, the fits at 500 mm, the
    backtests and the notes."""
    t1 = [_line(_HEAD1), _line(["---"] * len(_HEAD1))]
    t2 = [_line(_HEAD2), _line(["---"] * len(_HEAD2))]
    for r in sorted(doc["rows"], key=lambda r: (r["D [mm]"], r["case"])):
        a, b = _table_rows(r)
        t1.append(a)
        t2.append(b)
    fits = doc["scale fits"]
    body = [*t1, "", *t2, "", f"Fits y = a + b x, x = {MODELS[fits['model']]} (chosen) or "]
    body[-1] += f"{', '.join(MODELS[m] for m in MODELS if m != fits['model'])}:"
    body += ["", *_fit_lines(fits), ""]
    left = _left_out(fits)
    if left:
        body += ["Left out of the fits:", "", *left, ""]
    body += ["Backtests: each scale predicted from the smaller ensemble scales only:", ""]
    body += _backtest_lines(fits) if fits["backtests"] else ["(none: no scale above two ensembles)"]
    notes = [f"- {n[0].upper()}{n[1:]}." for n in doc["notes"]]
    weights = ", ".join(sorted({f"{r['m_s g [N]']:.3e}" for r in doc["rows"]}))
    tail = [
        f"*`{doc['command']}`; mean ± SE over the members (steady S: the plateau's SE, "
        f"plateaus.csv); n/a: one member or no data; m_s g = {weights} N; q: the prediction's "
        "97.5 % quantile (t at the fit's dof, 1.96 for two points).*"
    ]
    return "\n".join(body + (["", "Notes:", "", *notes] if notes else []) + [""] + tail)


# (key, members column, axis label) of the figure's panels
PANELS = (
    ("S_ss [-]", "members", "steady segregation index S"),
    ("t_ss [rev]", "t_ss members", "time to steady state [rev]"),
    ("mode amplitude [-]", "pattern members", "dominant angular-mode amplitude"),
    ("core contrast [-]", "pattern members", "core contrast of the large fraction"),
    ("share above mean [-]", "force members", "share of contacts above the mean force"),
    ("mean contact force [m_s g]", "force members", "mean contact force [m_s g]"),
)
_OFFSET = {"dry": 0.985, "wet": 1.015}  # dry and wet side by side at a scale


def _d_axis(ax, ticks: list[float]) -> None:
    from matplotlib.ticker import FixedLocator, NullLocator

    ax.set_xscale("log")
    ax.xaxis.set_major_locator(FixedLocator(ticks))
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xticklabels([f"{t:g}" for t in ticks])
    ax.set_xlim(min(ticks) / 1.25, max(ticks) * 1.25)
    ax.set_xlabel("drum diameter D [mm]")
    ax.grid(True, alpha=0.3)


def _measure_panel(ax, rows: list[dict], panel: tuple[str, str, str], colours: dict) -> None:
    """Mean ± SE per case and scale, the members as dots, 'k/n' where fewer members than the
    ensemble's have the measure; missing values named."""
    key, count, label = panel
    missing = []
    for case, col in colours.items():
        rs = sorted((r for r in rows if r["case"] == case), key=lambda r: r["D [mm]"])
        have = [r for r in rs if r[key] is not None]
        missing += [f"{case} {r['D [mm]']:g} mm" for r in rs if r[key] is None]
        for r in have:
            x = r["D [mm]"] * _OFFSET[case]
            vals = r["member values"].get(key, [])
            ax.plot([x] * len(vals), vals, ".", color=col, ms=4, alpha=0.45)
            if r[count] < r["members"]:
                ax.annotate(f"{r[count]}/{r['members']}", (x, r[key]), xytext=(6, -3),
                            textcoords="offset points", fontsize=7, color=col)  # fmt: skip
        xs = [r["D [mm]"] * _OFFSET[case] for r in have]
        es = [r[_se_key(key)] or 0.0 for r in have]
        ax.errorbar(xs, [r[key] for r in have], yerr=es, fmt="o-", color=col, capsize=4,
                    lw=1.4, ms=6, label=case)  # fmt: skip
    if key == "t_ss [rev]":
        for r in rows:
            ax.plot([r["D [mm]"]], [r["revolutions [rev]"]], "_", color="k", ms=18, mew=1.5)
        ax.text(0.02, 0.02, "black bars: end of the run", transform=ax.transAxes, fontsize=7)
        ax.set_ylim(bottom=0.0)
    if missing:
        ax.text(0.98, 0.02, "no data: " + ", ".join(missing), transform=ax.transAxes,
                ha="right", fontsize=7, color="dimgrey")  # fmt: skip
    ax.set_ylabel(label)


def _fit_band(ax, v: dict, colour: str) -> None:
    """The fitted line from the smallest scale to 500 mm, its 95 % band and the prediction."""
    d = np.geomspace(min(v["scales [mm]"]), 1000.0 * TARGET_D, 100) / 1000.0
    x = model_x(v["model"], d, np.full_like(d, v["d_large [mm]"] / 1000.0))
    X = np.column_stack([np.ones_like(x), x])
    y = X @ np.array([v["intercept"], v["slope"]])
    half = v["q975"] * np.sqrt(np.einsum("ij,jk,ik->i", X, np.array(v["covariance"]), X))
    ax.plot(1000.0 * d, y, "--", color=colour, lw=1.2)
    ax.fill_between(1000.0 * d, y - half, y + half, color=colour, alpha=0.15, lw=0)
    err = [[v["prediction"] - v["ci95_low"]], [v["ci95_high"] - v["prediction"]]]
    ax.errorbar([1000.0 * TARGET_D], [v["prediction"]], yerr=err, fmt="s", color=colour, capsize=5)


def _panel_fits(doc: dict, key: str) -> dict[str, dict]:
    """case -> the chosen model's fit of the panel's measure, where it predicts 500 mm."""
    by = {(k, c): m for m, _, k, c in MEASURES}
    return {
        c: v
        for v in doc["scale fits"]["fits"]
        for c in CASES
        if v["model"] == CHOSEN and v["allowed"] and by.get((key, c)) == v["measure"]
    }


def _verdict_title(doc: dict) -> str:
    """One line per distinct verdict of the steady S at 500 mm (the chosen model)."""
    by: dict[str, list[str]] = {}
    for v in doc["scale fits"]["fits"]:
        if v["model"] != CHOSEN or v["measure"] not in ("S dry", "S wet"):
            continue
        text = (
            f"S(500 mm) = {v['prediction']:.3f}, 95 % [{v['ci95_low']:.3f}, "
            f"{v['ci95_high']:.3f}] (x{v['factor']:.3g} in D)"
            if v["allowed"]
            else f"no prediction at 500 mm: {v['reason']}"
        )
        by.setdefault(text, []).append(v["measure"].split()[1])
    return "\n".join(f"{', '.join(cases)}: {text}" for text, cases in by.items())


def figure(doc: dict, path: Path) -> None:
    """The measures of PANELS against D (log axis, ticks at the scales); the fits of the chosen
    model with their 95 % band to 500 mm where they predict it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from drumpost.plots import RUN_COLOURS

    colours = {c: RUN_COLOURS[c] for c in CASES if any(r["case"] == c for r in doc["rows"])}
    ticks = sorted({r["D [mm]"] for r in doc["rows"]})
    if any(_panel_fits(doc, key) for key, _, _ in PANELS):
        ticks.append(1000.0 * TARGET_D)
    fig, axes = plt.subplots(2, 3, figsize=(14, 8.4))
    for ax, panel in zip(axes.flat, PANELS):
        _measure_panel(ax, doc["rows"], panel, colours)
        _d_axis(ax, ticks)
        for case, v in _panel_fits(doc, panel[0]).items():
            _fit_band(ax, v, colours[case])
    axes[0, 0].set_title(_verdict_title(doc), fontsize=8)
    axes[0, 0].legend(fontsize=8)
    studies = ", ".join(
        dict.fromkeys(
            f"{r['study']} ({r['D [mm]']:g} mm, {r['revolutions [rev]']:g} rev)"
            for r in doc["rows"]
        )
    )
    fig.suptitle(
        f"The paper's measures against drum size: {studies}\nmean ± SE over the members "
        "(steady S: the plateau's SE), members as dots, k/n: members with the measure",
        fontsize=11,
    )
    if doc["notes"]:
        fig.text(0.01, 0.005, "; ".join(doc["notes"]), fontsize=8, color="dimgrey")
    fig.tight_layout(rect=(0, 0.025, 1, 1))
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120)
    plt.close(fig)


def run(specs: list[str], config: Path, results: Path, out: Path, fig: Path | None) -> dict:
    """Build, write trend.csv / trend.json to out/ and the figure (None: no figure)."""
    doc = build(specs, config, results)
    write(doc, out)
    if fig is not None:
        figure(json_ready(doc), fig)
    return doc
