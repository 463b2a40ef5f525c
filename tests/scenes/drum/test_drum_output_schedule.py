"""The output schedule of the drum cases on the `test` preset (docs/drum-cases.md "Outputs").

Expected steps come from the schedule's definition, computed here: outputs at every multiple
of n_out = round(out_every_rev T / dt) up to n_rot = round(revolutions T / dt) (T = 60 s
sqrt(D / 0.5 m), dt from the log's timestep command), pair dumps at the output step nearest to
each time of pair_times_s (seconds of the paper's drum, 60 s per revolution), times beyond the
rotation dropped. The rotation runs in chunks ending at every output step, so that a scheduled
and an unscheduled output both fall on a chunk boundary (a new chunk's setup).
"""

from __future__ import annotations

import gzip
import math
import re
import subprocess
from pathlib import Path

import drum_outputs as do
import pytest
from drum_outputs import PRESET

D = do.preset_value(PRESET, "D")
REVS = do.preset_value(PRESET, "revolutions")
EVERY = do.preset_value(PRESET, "out_every_rev")
TIMES = (0.0, 0.4, 900.0)  # s of the paper's drum: the start, output 2, after the run


def _step(name: str) -> int:
    return int(re.match(r"(?:particles|pairs)_(\d+)\.dump\.gz$", name).group(1))


@pytest.fixture(scope="module")
def scheduled_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    work = tmp_path_factory.mktemp("sched")
    extra = (
        "-var",
        "pair_times_s",
        ",".join(f"{t:g}" for t in TIMES),
        "-var",
        "dump_ext",
        "dump.gz",
        "-var",
        "checkpoint_every_rev",
        repr(EVERY),
    )
    rundir, _ = do.run_case("drum_dry", PRESET, work, 1, "lsd", "primitive", extra=extra)
    return rundir


def _expected(rundir: Path) -> tuple[set[int], set[int]]:
    dt = do.log_timestep(rundir / "log.liggghts")
    period = do.froude_period(D)
    n_out = round(EVERY * period / dt)
    n_rot = round(REVS * period / dt)
    outputs = set(range(0, n_rot + 1, n_out))
    pairs = {n_out * round(t / 60.0 / EVERY) for t in TIMES} & outputs
    return outputs, pairs


def test_pair_dumps_exactly_at_the_scheduled_steps(scheduled_run: Path) -> None:
    outputs, pairs = _expected(scheduled_run)
    assert len(outputs) == 4 and pairs == {0, sorted(outputs)[2]}  # the test preset's 4 outputs
    found = {_step(p.name) for p in scheduled_run.glob("pairs_*")}
    assert found == pairs
    assert {_step(p.name) for p in scheduled_run.glob("particles_*")} == outputs
    assert not list(scheduled_run.glob("*.dump"))  # dump_ext dump.gz: no text dump


def test_scheduled_frames_are_gzip_frames_of_their_step(scheduled_run: Path) -> None:
    for p in sorted(scheduled_run.glob("*_*.dump.gz")):
        with gzip.open(p, "rt") as f:  # fails unless gzip
            head = [f.readline() for _ in range(4)]
        assert head[0].startswith("ITEM: TIMESTEP") and int(head[1]) == _step(p.name)
        assert int(head[3]) > 0  # particles / contacts of the settled bed


@pytest.mark.parametrize(
    "var, value, words",
    [
        ("pair_times_s", "0,x", ("pair_times_s", "'x'", "not a time")),
        ("dump_ext", "gz", ("dump_ext", "gz", "allowed dump", "dump.gz")),
    ],
)
def test_bad_schedule_is_refused_before_the_fill(tmp_path: Path, var, value, words) -> None:
    with pytest.raises(RuntimeError) as err:
        do.run_case("drum_dry", PRESET, tmp_path, 1, "lsd", extra=("-var", var, value))
    line = next(ln for ln in str(err.value).splitlines() if "drum: ERROR:" in ln)
    assert all(w in line for w in words), line
    assert not (tmp_path / f"drum_dry_{PRESET}").exists()  # nothing started


def test_schedule_of_another_drum_is_the_same_revolutions(tmp_path: Path) -> None:
    # a 200 mm drum: T = 60 s sqrt(0.2 / 0.5); the paper's figure times are the outputs at
    # 120, 260, 340, 360 s x T / 60 s, i.e. outputs 60, 130, 170, 180 of 1/30 revolution
    period, dt, every = 60.0 * math.sqrt(0.2 / 0.5), 1.0e-5, 1.0 / 30.0
    n_out, n_rot = round(every * period / dt), round(6 * period / dt)
    out = tmp_path / "schedule.in"
    subprocess.run(
        [
            "sh",
            str(do.CASES / "drum_run.sh"),
            "outputs",
            str(out),
            "runs/x",
            "dump.gz",
            "120,260,340,360,400",
            repr(every),
            "1",
            str(n_out),
            str(n_rot),
        ],
        check=True,
    )
    steps = re.search(r'pair_steps string "([\d ]+)"', out.read_text()).group(1).split()
    assert [int(s) for s in steps] == [k * n_out for k in (60, 130, 170, 180)]


def test_the_end_of_the_run_takes_the_last_output_when_the_next_one_lies_past_it(
    tmp_path: Path,
) -> None:
    # n_rot a few steps short of 180 outputs (the full drum: 180 x 140,753 > 25,335,330): 360 s
    # is the end of the run, its nearest output lies past it, so it takes output 179; 400 s is
    # after the end and is dropped
    n_out = 1000
    n_rot = 180 * n_out - 7
    out = tmp_path / "schedule.in"
    cmd = ["sh", str(do.CASES / "drum_run.sh"), "outputs", str(out), "runs/x", "dump.gz"]
    subprocess.run(
        [*cmd, "0,120,360,400", repr(1.0 / 30.0), "1", str(n_out), str(n_rot)], check=True
    )
    steps = re.search(r'pair_steps string "([\d ]+)"', out.read_text()).group(1).split()
    assert [int(s) for s in steps] == [0, 60 * n_out, 179 * n_out]
