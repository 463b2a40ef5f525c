"""Runs of the drum cases on the `test` preset, shared by the tests of this folder.

Each case (dry, wet) runs once per test session under `mpirun -np 2` in a temporary directory
(never in the repository); the dry run has the drum STL as walls (turned by move/mesh), the wet
run the primitive walls (the cases' default), so both wall kinds are covered.  Binary:
$LIGGGHTS_BIN (default build/liggghts); contact models: $DRUM_TEST_MODEL (default lsd, the pack's
models; `stock` = Debian's stock models).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import drum_outputs as do
import pytest
from drum_outputs import PRESET

NP_RANKS = 2


@dataclass
class DrumRun:
    case: str
    rundir: Path
    output: str


def _model() -> str:
    return os.environ.get("DRUM_TEST_MODEL", "lsd")


_RUNS: dict[str, DrumRun] = {}


def _get(case: str, factory: pytest.TempPathFactory) -> DrumRun:
    if case not in _RUNS:
        work = factory.mktemp(case)
        walls = do.walls_of(case, _model())
        rundir, out = do.run_case(case, PRESET, work, NP_RANKS, _model(), walls)
        _RUNS[case] = DrumRun(case, rundir, out)
    return _RUNS[case]


@pytest.fixture(scope="session", params=["drum_dry", "drum_wet"], ids=["dry", "wet"])
def drum_run(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> DrumRun:
    return _get(request.param, tmp_path_factory)


@pytest.fixture(scope="session")
def wet_run(tmp_path_factory: pytest.TempPathFactory) -> DrumRun:
    return _get("drum_wet", tmp_path_factory)


@pytest.fixture(scope="session")
def dry_run(tmp_path_factory: pytest.TempPathFactory) -> DrumRun:
    return _get("drum_dry", tmp_path_factory)
