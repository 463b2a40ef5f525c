"""The report's summary: ``summary.md`` and the same content as ``summary.html``."""

from __future__ import annotations

import html
import re
import sys
from pathlib import Path
from typing import Dict, List

import numpy as np

from .outputs import check_writable

__all__ = ["write_summary"]


def _fmt(v, nd: int = 4) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return "-" if not np.isfinite(v) else f"{v:.{nd}g}"
    return str(v)


def _md_header(results: List, o) -> List[str]:
    from . import __version__

    made = (
        f"Made by drumpost {__version__}: `{o.command}`"
        if getattr(o, "command", None)
        else f"Made by drumpost {__version__}."
    )
    tracked = (
        f" (tracked: {o.species.tracked})"
        if o.species.by == "radius"
        else f" (tracked types {sorted(o.species.types)})"
    )
    return [
        "# drumpost report",
        "",
        made,
        "",
        f"Runs: {', '.join(r.label for r in results)}. Segregation cells "
        + ", ".join(f"{r.cell * 1e3:.3g} mm ({r.label})" for r in results)
        + f"; species by {o.species.by}{tracked}; drum axis {o.geometry.axis}, inner radius "
        + ", ".join(f"{r.radius * 1e3:.4g} mm ({r.label}, {r.radius_source})" for r in results)
        + ".",
    ]


def _md_segregation(results: List) -> List[str]:
    md = [
        "",
        "## Segregation index",
        "",
        "| run | frames | time/rev source | S first | S last | S_ss (median of last 20 %) | "
        "end of fast mixing | steady from | steady reached | S of a random mix |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        S = r.series.array("S")
        st = r.stages
        unit = {"revolutions": " rev", "time (s)": " s", "step": " steps"}[r.series.x()[1]]
        md.append(
            f"| {r.label} | {S.size} | {r.time_source} | {_fmt(float(S[0]))} | "
            f"{_fmt(float(S[-1]))} | {_fmt(st.S_steady if st else None)} | "
            f"{_fmt(st.x_fast_end if st else None)}{unit if st else ''} | "
            f"{_fmt(st.x_steady_start if st else None)}{unit if st else ''} | "
            f"{'yes' if st and st.steady_reached else 'no'} | "
            + (f"{r.random_floor[0]:.4f} +/- {r.random_floor[1]:.4f}" if r.random_floor else "-")
            + " |"
        )
    return md + [
        "",
        "(S of a random mix: the species of the final frame's particles randomly permuted "
        "over the same positions, 20 samples -- the floor S approaches for perfect mixing "
        "with these cells.)",
    ]


def _md_pattern(pats: List[Dict]) -> List[str]:
    if not pats:
        return []
    md = [
        "",
        "## Final pattern",
        "",
        "| run | pattern | petals | dominant mode amplitude | noise | core contrast |",
        "|---|---|---|---|---|---|",
    ]
    for p in pats:
        md.append(
            f"| {p['label']} | {p['pattern']} | {p['n_petals']} | "
            f"{_fmt(p['dominant_amplitude'], 3)} | {_fmt(p['noise_amplitude'], 3)} | "
            f"{_fmt(p['core_contrast'], 3)} |"
        )
    return md


def _md_forces(fstats: List[Dict]) -> List[str]:
    if not fstats:
        return []
    md = [
        "",
        "## Force networks (last pair frame)",
        "",
        "| run | step | contacts | Z | LL / SS / LS | <f_contact> (N) | bridges | "
        "bridges per particle |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for s in fstats:
        shares = " / ".join(_fmt(s.get(k), 3) for k in ("share_LL", "share_SS", "share_LS"))
        bpp = _fmt(s.get("bridges_per_particle"), 3)
        if not s.get("bridges_complete"):
            bpp += " (non-touching only)"
        if "mean_bridge_count" in s:
            bpp += f"; column {s['bridge_count_column']}: {_fmt(s['mean_bridge_count'], 3)}"
        md.append(
            f"| {s['label']} | {s['step']} | {s['n_contacts']} | "
            f"{_fmt(s['coordination_number'], 3)} | {shares} | "
            f"{_fmt(s['mean_contact_force'], 3)} | {s['n_bridges']} | {bpp} |"
        )
    return md


def _md_checks(checks) -> List[str]:
    md = [
        "",
        "## The paper's qualitative findings",
        "",
        "| check | run | result | value | criterion |",
        "|---|---|---|---|---|",
    ]
    for c in checks:
        d = c.as_dict()
        md.append(
            f"| {d['check']} | {d['run']} | {d['result']} | {d['value']} | {d['criterion']} |"
        )
    return md


#: what each CSV of a report holds (by file name; ``segregation_<label>.csv`` by prefix)
CSV_DESCRIPTIONS = {
    "stages.csv": "mixing stages of each run (stage rule)",
    "plateaus.csv": "plateau means with standard error and 95 % interval",
    "members.csv": "ensemble members",
    "pattern.csv": "final pattern of each run (petal / moon / mixed, amplitudes)",
    "force_stats.csv": "force-network statistics of the last pair frame",
    "checks.csv": "the paper's qualitative findings, checked",
}


def _md_data_files(out: Path) -> List[str]:
    csvs = sorted(p.name for p in out.glob("*.csv"))
    if not csvs:
        return []
    md = ["", "## Data files", ""]
    for name in csvs:
        what = CSV_DESCRIPTIONS.get(name)
        if what is None and name.startswith("segregation_"):
            what = (
                f"S per frame of run {name[len('segregation_') : -4]} (step, time, revolutions, S)"
            )
        md.append(f"- [{name}]({name})" + (f": {what}" if what else ""))
    return md


def _with_contents(md: List[str]) -> List[str]:
    """A contents list of the ``##`` sections, after the header paragraph."""
    heads = [ln[3:] for ln in md if ln.startswith("## ")]
    at = next((i for i, ln in enumerate(md) if ln.startswith("## ")), len(md))
    toc = ["", "## Contents", ""] + [f"- [{h}](#{slug(h)})" for h in heads]
    return md[:at] + toc[1:] + [""] + md[at:]


def write_summary(
    out: Path, results: List, figs, checks, fstats, pats, o, force: bool, groups_md=()
) -> Path:
    """Write summary.md and summary.html; print the "Not produced" list to stderr.
    ``groups_md``: the plateau and ensemble sections (:mod:`drumpost.report_groups`)."""
    md = _md_header(results, o) + _md_segregation(results) + list(groups_md)
    md += _md_pattern(pats) + _md_forces(fstats) + _md_checks(checks)
    problems = [(r.label, p) for r in results for p in r.problems]
    if problems:
        md += ["", "## Not produced", ""] + [f"- {lab}: {p}" for lab, p in problems]
    md += _md_data_files(out)
    md += ["", "## Figures", ""]
    allfigs = figs + [f for r in results for f in r.figures]
    for cap, name in allfigs:
        md += [f"### {cap}", "", f"![{cap}]({name})", ""]
    md = _with_contents(md)
    md_path = check_writable(out / "summary.md", force)
    md_path.write_text("\n".join(md) + "\n")
    _write_html(out, md, allfigs, force)
    for lab, p in problems:
        print(f"drumpost report: {lab}: {p}", file=sys.stderr)
    return md_path


_CODE = re.compile(r"`([^`]+)`")
_LINK = re.compile(r"\[([^\]]+)\]\(([^)\s]+)\)")


def slug(title: str) -> str:
    """The anchor of a heading, as GitHub makes it: lower case, punctuation dropped, spaces to
    hyphens."""
    return re.sub(r"[^\w\- ]", "", title.strip().lower()).replace(" ", "-")


def inline_html(text: str) -> str:
    """One line of the summary's Markdown as HTML: escaped, `code` and [text](link) rendered."""
    out = html.escape(text, quote=False)
    out = _CODE.sub(r"<code>\1</code>", out)
    return _LINK.sub(lambda m: f'<a href="{html.escape(m.group(2))}">{m.group(1)}</a>', out)


def _table_row(line: str, head: bool) -> str:
    tag = "th" if head else "td"
    cells = [inline_html(c.strip()) for c in line.strip().strip("|").split("|")]
    return "<tr>" + "".join(f"<{tag}>{c}</{tag}>" for c in cells) + "</tr>"


def _html_line(line: str) -> str:
    if line.startswith("!["):
        cap, name = line[2:].split("](")
        src = html.escape(name[:-1])
        return f'<figure><a href="{src}"><img src="{src}" alt="{html.escape(cap)}"></a></figure>'
    for prefix, tag in (("### ", "h3"), ("## ", "h2"), ("# ", "h1")):
        if line.startswith(prefix):
            title = line[len(prefix) :]
            return f'<{tag} id="{slug(title)}">{inline_html(title)}</{tag}>'
    return f"<p>{inline_html(line)}</p>" if line else ""


def markdown_html(md: List[str]) -> List[str]:
    """The summary's Markdown subset (headings, paragraphs, lists, tables, images) as HTML."""
    body: List[str] = []
    block = None  # "table" or "ul" while one is open
    for line in md:
        kind = "table" if line.startswith("|") else "ul" if line.startswith("- ") else None
        if block and kind != block:
            body.append(f"</{block}>")
            block = None
        if kind == "table":
            if set(line.replace("|", "").strip()) <= {"-"}:
                continue  # the header separator
            body.append(_table_row(line, head=block is None) if block else "<table>")
            if block is None:
                body[-1] += _table_row(line, head=True)
                block = "table"
        elif kind == "ul":
            if block is None:
                body.append("<ul>")
                block = "ul"
            body.append(f"<li>{inline_html(line[2:])}</li>")
        elif line:
            body.append(_html_line(line))
    if block:
        body.append(f"</{block}>")
    return body


def _write_html(out: Path, md: List[str], figs, force: bool) -> None:
    style = (
        "body{font-family:sans-serif;max-width:1000px;margin:auto;padding:1em}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 8px}"
        "img{max-width:100%}code{background:#f2f2f2;padding:0 3px}h3{font-size:1em}"
    )
    page = (
        f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>drumpost report</title>"
        f"<style>{style}</style></head><body>\n"
        + "\n".join(markdown_html(md))
        + "\n</body></html>\n"
    )
    check_writable(out / "summary.html", force).write_text(page)
