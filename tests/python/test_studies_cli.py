"""The `studies` command (studies/studies/_cli): `--help` of it and of every subcommand, the
commands ensemble.py offered, the one-line pointer that benchmarks/ensemble.py prints, and the
rules of the repository's Python: no `sys.path.insert`, benchmarks -> studies -> drumpost."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from drumpost.plateau import PlateauWindow
from studies._cli import COMMANDS, build_parser, main
from studies.member import Frozen
from studies.paths import REPO as STUDIES_REPO
from studies.paths import portable

REPO = Path(__file__).resolve().parents[2]
OWN_PYTHON = ("postprocess", "studies", "benchmarks", "tests", "cases")


def test_the_commands_are_those_of_the_ensemble_workflow():
    names = [c.NAME for c in COMMANDS]
    assert names == ["run", "status", "report", "findings", "liquid", "trend", "compare", "freeze"]


@pytest.mark.parametrize(
    "argv", [[], *[[c.NAME] for c in COMMANDS]], ids=lambda a: a[0] if a else "studies"
)
def test_help_of_the_command_and_every_subcommand(argv: list[str], capsys):
    with pytest.raises(SystemExit) as done:
        main([*argv, "--help"])
    assert done.value.code == 0
    assert "usage: studies" in capsys.readouterr().out


def test_the_console_script_runs():
    exe = Path(sys.executable).parent / "studies"
    out = subprocess.run([exe, "--help"], capture_output=True, text=True, check=True).stdout
    assert "freeze" in out and "trend" in out


def test_an_unknown_study_is_one_error_line(capsys):
    assert main(["status", "no_such_study"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("studies status: error: study 'no_such_study'")


# the subcommands of the former benchmarks/ensemble.py (its docstring before the move, c0df52e)
OLD_SUBCOMMANDS = ("run", "status", "report", "findings", "trend", "compare", "freeze")


@pytest.mark.parametrize("sub", OLD_SUBCOMMANDS)
def test_the_old_script_exits_2_naming_the_new_command(sub: str):
    argv = [sub, "dtkn60", "--case", "dry"]
    proc = subprocess.run(
        [sys.executable, str(REPO / "benchmarks" / "ensemble.py"), *argv],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2 and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and f"`studies {sub} dtkn60 --case dry`" in lines[0]
    assert sub in [c.NAME for c in COMMANDS]  # the command it names exists


def test_the_old_script_without_a_subcommand_names_the_new_help():
    proc = subprocess.run(
        [sys.executable, str(REPO / "benchmarks" / "ensemble.py")], capture_output=True, text=True
    )
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "`studies --help`" in proc.stderr


@pytest.mark.parametrize(
    ("old", "new"),
    [("ensemblekit.runner", "studies.<module>"), ("benchkit.casevars", "studies.casevars")],
)
def test_the_old_modules_fail_to_import_naming_the_new_one(old: str, new: str):
    proc = subprocess.run(
        [sys.executable, "-c", f"import {old}"],
        cwd=REPO / "benchmarks",
        capture_output=True,
        text=True,
    )
    assert proc.returncode != 0
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: ") and f"import {new}" in last


def _python_files() -> list[Path]:
    files = subprocess.run(
        ["git", "-C", str(REPO), "ls-files", "--", *(f"{d}/*.py" for d in OWN_PYTHON)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    return [REPO / f for f in files if (REPO / f).is_file()]


def test_no_module_edits_the_import_path():
    hits = [p for p in _python_files() if re.search(r"sys\.path\.(insert|append)", p.read_text())]
    assert hits == [p for p in hits if p.name == "test_studies_cli.py"]


def test_dependencies_run_benchmarks_to_studies_to_drumpost():
    imports = re.compile(r"^\s*(?:from|import)\s+(benchkit|studies)\b", re.M)
    for p in _python_files():
        top = p.relative_to(REPO).parts[0]
        found = set(imports.findall(p.read_text()))
        if top == "postprocess":
            assert not found, p
        if top == "studies":
            assert "benchkit" not in found, p


def test_the_parser_keeps_the_global_options():
    a = build_parser().parse_args(["--results", "r", "--runs", "x", "status", "s", "--case", "dry"])
    assert (str(a.results), str(a.runs), a.study, a.case) == ("r", "x", "s", "dry")


@pytest.mark.parametrize(
    "window",
    [PlateauWindow(1.47, 1.97, 16, True), PlateauWindow(0.367, 3.0, 80, False),
     PlateauWindow(12.5, 130.0, 200, True)],
)  # fmt: skip
def test_the_window_text_parses_back_to_its_fields(window: PlateauWindow):
    for unit in ("", "rev"):
        assert PlateauWindow.parse(window.text(unit)) == window


def test_results_name_paths_relative_to_the_repository_and_the_frozen_root(tmp_path: Path):
    assert STUDIES_REPO == REPO
    assert portable(f"{REPO}/runs/ensemble/s/dry_f0.2_k1_s1") == "runs/ensemble/s/dry_f0.2_k1_s1"
    root = tmp_path / "frozen"
    frozen = Frozen("1f7ca3d", root / "study-1f7ca3d" / "cases", root / "bin" / "liggghts-1f7ca3d",
                    "0" * 64, root)  # fmt: skip
    assert frozen.portable(str(frozen.binary)) == "<frozen-root>/bin/liggghts-1f7ca3d"
    assert frozen.portable(str(frozen.casedir)) == "<frozen-root>/study-1f7ca3d/cases"
    assert portable("-var") == "-var"


def test_results_name_other_folders_of_the_machine_by_their_last_name_only():
    out = "<outside-repo>"
    assert portable(f"run.py --out /tmp/bench_mpi --full-from {REPO}/runs/x") == (
        f"run.py --out {out}/bench_mpi --full-from runs/x"
    )
    assert portable('"binary": "/work/wt-out/benchmarks/results/work/liggghts"') == (
        f'"binary": "{out}/liggghts"'
    )
    assert portable(f'"cwd": "{REPO}"') == '"cwd": "."'
    # units and ratios are not paths
    assert portable("instr/bead-step, s/step, 1/s") == "instr/bead-step, s/step, 1/s"


def test_committed_results_name_no_folder_of_the_machine_that_made_them():
    machine = re.compile(r"(?<![\w.-])/(?:work|tmp|home|root)/")
    tracked = subprocess.run(
        ["git", "ls-files", "studies/results", "benchmarks/results"],
        cwd=REPO, capture_output=True, text=True, check=True,
    ).stdout.split()  # fmt: skip
    files = [REPO / p for p in tracked if Path(p).suffix in (".json", ".md", ".csv", ".txt")]
    assert files
    assert [p for p in files if machine.search(p.read_text(encoding="utf-8"))] == []


def test_no_function_of_the_package_is_longer_than_80_lines():
    import ast

    long = []
    for path in sorted((REPO / "studies" / "studies").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            is_function = isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
            if is_function and node.end_lineno - node.lineno + 1 > 80:
                long.append(f"{path.name}:{node.lineno} {node.name}")
    assert not long


def test_every_command_module_has_its_parts():
    for cmd in COMMANDS:
        assert callable(cmd.add_args) and callable(cmd.run), cmd.__name__
        assert cmd.NAME and cmd.HELP and cmd.DESCRIPTION, cmd.__name__
