"""`studies findings` on synthetic run folders: drumpost's report is called as a function over
the dry and wet members, the kept files land in findings_<setting>/, the summary names the
command of command.txt (not the temporary report folder) and links only to files beside it."""

from __future__ import annotations

import json
import re
from pathlib import Path

from test_drumpost_ensemble_cli import mixing_run

from studies._cli import main as studies_main
from studies.findings import KEEP

CONFIG = """seed_pairs = [[15485863, 32452843], [15485867, 32452863]]
[studies.syn]
preset = "test"
D = 0.04
revolutions = 1
cases = ["dry", "wet"]
settings = [[0.2, 1.0]]
seeds = 2
cell = 0.02
"""


def _study(tmp: Path) -> list[str]:
    (tmp / "studies.toml").write_text(CONFIG)
    argv = ["--config", str(tmp / "studies.toml"), "--runs", str(tmp / "runs")]
    for case, share in (("dry", 0.45), ("wet", 0.9)):
        for k in (1, 2):
            name = f"{case}_f0.2_k1_s{k}"
            mixing_run(tmp / "runs" / "syn" / name, share, 10 * k + len(case))
            res = tmp / "results" / "syn" / name
            res.mkdir(parents=True)
            (res / "member.json").write_text(json.dumps({"status": "complete", "files": {}}))
    return [*argv, "--results", str(tmp / "results")]


def test_findings_keep_drumposts_outputs_with_a_portable_summary(tmp_path: Path, capsys):
    argv = _study(tmp_path)
    assert studies_main([*argv, "findings", "syn"]) == 0
    out = tmp_path / "results" / "syn" / "findings_f0.2_k1"
    assert "findings of syn f0.2_k1" in capsys.readouterr().out
    kept = {p.name for p in out.iterdir()}
    assert {"checks.csv", "plateaus.csv", "members.csv", "summary.md", "command.txt"} <= kept
    assert kept <= {*KEEP, "command.txt"}
    command = (out / "command.txt").read_text().strip()
    assert command.startswith("drumpost report --no-progress --cell 0.02 --group dry ")
    summary = (out / "summary.md").read_text()
    assert f"Made by drumpost 0.1.0: `{command}`" in summary.splitlines()[2]
    assert " -o " not in summary and "--force" not in summary
    targets = re.findall(r"\]\(([^)#\s]+)\)", summary)
    assert targets and all((out / t).is_file() for t in targets), targets


def test_findings_need_the_run_folders(tmp_path: Path, capsys):
    argv = _study(tmp_path)
    for k in (1, 2):
        (tmp_path / "runs" / "syn" / f"wet_f0.2_k1_s{k}" / "log.liggghts").unlink()
    assert studies_main([*argv, "findings", "syn"]) == 2
    assert "(wet: 0)" in capsys.readouterr().err


def test_a_wet_only_study_gets_the_findings_of_its_one_case(tmp_path: Path):
    argv = _study(tmp_path)
    config = tmp_path / "studies.toml"
    config.write_text(CONFIG.replace('cases = ["dry", "wet"]', 'cases = ["wet"]'))
    assert studies_main([*argv, "findings", "syn"]) == 0
    out = tmp_path / "results" / "syn" / "findings_f0.2_k1"
    command = (out / "command.txt").read_text()
    assert "--group wet " in command and "--group dry" not in command
    labels = [line.split(",")[0] for line in (out / "plateaus.csv").read_text().splitlines()[1:]]
    assert labels == ["wet"]
