"""Study definitions of studies/ensemble_studies.toml (studies/studies/config.py):
a study's further case variables (`vars`) reach every member's command line, and what a
member cannot honour is refused with a line that names the key: a variable the runner sets
itself, a value that is not a number or a word, a name the frozen case files do not define
(LIGGGHTS would ignore it silently)."""

from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import pytest

from studies.config import ConfigError, load_study
from studies.member import Frozen, command
from studies.runner import StudyError, resolve_frozen

REPO = Path(__file__).resolve().parents[2]

STUDY = """
seed_pairs = [[15485863, 32452843], [86028121, 49979687]]
[studies.s]
preset = "medium"
D = 0.1
revolutions = 6
cases = ["dry"]
settings = [[0.1, 1.0]]
seeds = 2
vars = {VARS}
"""


def _load(tmp_path: Path, vars_toml: str):
    path = tmp_path / "studies.toml"
    path.write_text(STUDY.replace("{VARS}", vars_toml))
    return load_study("s", path)


def test_study_vars_reach_every_member_command(tmp_path: Path) -> None:
    study = _load(tmp_path, '{ paper_counts = 1, fill = 0.4, walls = "primitive" }')
    frozen = Frozen("abc1234", REPO / "cases", Path("/bin/true"), "0" * 64)
    for m in study.members():
        cmd = command(m, study, frozen, tmp_path / m.name, 0)
        pairs = {cmd[i + 1]: cmd[i + 2] for i, a in enumerate(cmd[:-2]) if a == "-var"}
        assert pairs["paper_counts"] == "1" and pairs["walls"] == "primitive"
        assert float(pairs["fill"]) == 0.4
        assert pairs["seed_small"] == str(m.seeds[0])


@pytest.mark.parametrize(
    ("vars_toml", "named"),
    [
        ("{ kn_seed = 500 }", "vars.kn_seed: set by the runner"),
        ("{ rundir = 'x' }", "vars.rundir: set by the runner"),
        ("{ paper_counts = true }", "vars.paper_counts must be a number or a word"),
        ("{ paper_counts = [1] }", "vars.paper_counts must be a number or a word"),
        ("[1, 2]", "vars must be a table"),
    ],
)
def test_vars_the_runner_cannot_honour_are_refused(
    tmp_path: Path, vars_toml: str, named: str
) -> None:
    with pytest.raises(ConfigError, match=named.replace(".", r"\.")):
        _load(tmp_path, vars_toml)


@pytest.mark.parametrize(
    ("extra", "named"),
    [
        ("ranks = 0", "ranks must be an integer >= 1"),
        ("ranks = 2.0", "ranks must be an integer >= 1"),
        ("ranks = true", "ranks must be an integer >= 1"),
        ("keep_frames = [0.0, 7.0]", "keep_frames must be a list of revolutions in [0, 6]"),
        ("keep_frames = [-0.5]", "keep_frames must be a list of revolutions in [0, 6]"),
        ("keep_frames = 1.0", "keep_frames must be a list of revolutions in [0, 6]"),
    ],
)
def test_ranks_and_kept_frames_outside_their_range_are_refused(
    tmp_path: Path, extra: str, named: str
) -> None:
    path = tmp_path / "studies.toml"
    path.write_text(STUDY.replace("{VARS}", "{}") + extra + "\n")
    with pytest.raises(ConfigError, match=re.escape(named)):
        load_study("s", path)


def test_a_study_on_two_ranks_runs_its_members_under_mpirun(tmp_path: Path) -> None:
    path = tmp_path / "studies.toml"
    path.write_text(STUDY.replace("{VARS}", "{}") + "ranks = 2\nkeep_frames = [0, 0.5, 1]\n")
    study = load_study("s", path)
    assert study.ranks == 2 and study.keep_frames == (0.0, 0.5, 1.0)
    frozen = Frozen("abc1234", REPO / "cases", Path("/bin/true"), "0" * 64)
    cmd = command(study.members()[0], study, frozen, tmp_path / "m", 10)
    assert cmd[:3] == ["nice", "-n", "10"] and cmd[3] == "mpirun"
    assert cmd[cmd.index("-np") + 1] == "2" and cmd[cmd.index("-np") + 2] == "/bin/true"


def test_a_var_the_case_files_do_not_define_is_refused(tmp_path: Path) -> None:
    study = _load(tmp_path, "{ paper_count = 1 }")  # misspelt: the cases define paper_counts
    with pytest.raises(StudyError, match="vars paper_count are not variables of the case files"):
        resolve_frozen(study, "dry", tmp_path, binary=Path("/bin/true"), casedir=REPO / "cases")
    ok = _load(tmp_path, "{ paper_counts = 1 }")
    frozen = resolve_frozen(ok, "dry", tmp_path, binary=Path("/bin/true"), casedir=REPO / "cases")
    assert frozen.casedir == (REPO / "cases").resolve()


def test_a_members_dt_and_stiffness_follow_its_frozen_case_files(tmp_path: Path) -> None:
    # frozen cases with restitution 0.9 and kn_seed 500: the setting [0.1, 0.5] must run at
    # k_n = 0.5 x 500 and dt = 0.1 t_crit at e = 0.9 (not at the working tree's values)
    cases = tmp_path / "cases"
    shutil.copytree(REPO / "cases", cases)
    common = cases / "drum_common.in"
    text = re.sub(r"(?m)^variable restitution\s+index\s+\S+", "variable restitution index 0.9",
                  common.read_text())  # fmt: skip
    common.write_text(re.sub(r"(?m)^variable kn_seed\s+index\s+\S+", "variable kn_seed index 500",
                             text))  # fmt: skip
    path = tmp_path / "studies.toml"
    path.write_text(STUDY.replace("{VARS}", "{}").replace("[[0.1, 1.0]]", "[[0.1, 0.5]]"))
    study = load_study("s", path)
    m = study.members()[0]
    cmd = command(m, study, Frozen("abc1234", cases, Path("/bin/true"), "0" * 64), tmp_path, 0)
    pairs = {cmd[i + 1]: cmd[i + 2] for i, a in enumerate(cmd[:-2]) if a == "-var"}
    assert float(pairs["kn_seed"]) == 250.0
    # Verlet spring-dashpot, w0 = 1: t_crit = 2 (sqrt(1 + z^2) - z), t_c = pi / sqrt(1 - z^2)
    z = -math.log(0.9) / math.sqrt(math.pi**2 + math.log(0.9) ** 2)
    t_crit = 2.0 * (math.sqrt(1.0 + z * z) - z)
    t_c = math.pi / math.sqrt(1.0 - z * z)
    assert float(pairs["steps_per_tc"]) == pytest.approx(t_c / (0.1 * t_crit), rel=1e-12)
