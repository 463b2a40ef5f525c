"""The docs' generated tables (`<!-- table:NAME -->` regions) are those that benchmarks/tables.py
makes from the committed results, so a number in a doc cannot drift from its results file."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location("doc_tables", REPO / "benchmarks" / "tables.py")
tables = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tables)


def test_every_generated_region_matches_the_committed_results():
    assert tables.stale() == [], "run .venv/bin/python benchmarks/tables.py and commit the docs"


def test_the_docs_use_generated_tables_for_the_benchmark_groups():
    used = {
        m.group("name") for p in tables.doc_files() for m in tables.REGION.finditer(p.read_text())
    }
    groups = {r["group"] for r in json.loads(tables.RESULTS.read_text())["rows"]}
    for g in groups:
        assert any(name.startswith(f"bench-{g}") for name in used), f"no doc shows group {g}"


def test_an_edited_number_in_a_region_is_found_stale_and_restored(tmp_path: Path):
    rows = json.loads(tables.RESULTS.read_text())["rows"]
    row = next(r for r in rows if r["group"] == "models" and "loop time" in r["quantity"])
    name = "bench-models-time"
    good = tables.render(f"# doc\n<!-- table:{name} -->\n<!-- /table -->\n", {})
    value = tables._fmt(row["value"])
    assert f"| {value} |" in good
    doc = tmp_path / "doc.md"
    doc.write_text(good)
    assert tables.stale([doc]) == []
    doc.write_text(good.replace(f"| {value} |", f"| {value}9 |", 1))
    assert tables.stale([doc]) == [doc]
    assert tables.render(doc.read_text(), {}) == good


def test_the_caption_names_date_commit_and_command():
    data = json.loads(tables.RESULTS.read_text())
    group = data["rows"][0]["group"]
    text = tables.caption(data, [group])
    inv = [i for i in data["raw"]["invocations"] if group in i["groups"]][-1]
    assert inv["machine"]["utc"][:10] in text and inv["machine"]["git"] in text
    assert "run.py" in text


def test_an_unknown_table_name_is_an_error():
    with pytest.raises(SystemExit, match="unknown table 'nope'"):
        tables.render("<!-- table:nope -->\n<!-- /table -->\n", {})
