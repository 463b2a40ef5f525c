"""Where an interrupted ensemble member resumes (studies/studies/attempts.py): the rule
is the cases' own (docs/drum-cases.md, "Long runs"): the newest checkpoints.txt line whose file
exists with exactly the recorded size; a finished run is not resumed."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from studies import attempts

REPO = Path(__file__).resolve().parents[2]


def _folder(tmp_path: Path, sizes: dict[str, int], lines: list[str]) -> Path:
    for name, size in sizes.items():
        (tmp_path / name).write_bytes(b"x" * size)
    (tmp_path / "checkpoints.txt").write_text("".join(ln + "\n" for ln in lines))
    return tmp_path


LINES = [
    "checkpoint step 0 revolutions 0 file settled.restart bytes 100",
    "checkpoint step 20228 revolutions 0.04 file checkpoint.1.restart bytes 120",
    "checkpoint step 40456 revolutions 0.08 file checkpoint.0.restart bytes 130",
]


def test_the_newest_complete_checkpoint_is_the_resume_point(tmp_path: Path) -> None:
    sizes = {"settled.restart": 100, "checkpoint.1.restart": 120, "checkpoint.0.restart": 130}
    assert attempts.resume_step(_folder(tmp_path, sizes, LINES)) == 40456


def test_a_truncated_newest_checkpoint_falls_back_to_the_one_before(tmp_path: Path) -> None:
    sizes = {"settled.restart": 100, "checkpoint.1.restart": 120, "checkpoint.0.restart": 77}
    assert attempts.resume_step(_folder(tmp_path, sizes, LINES)) == 20228


def test_a_finished_run_or_a_folder_without_checkpoints_is_not_resumed(tmp_path: Path) -> None:
    assert attempts.resume_step(tmp_path) is None
    sizes = {"settled.restart": 100, "checkpoint.1.restart": 120, "checkpoint.0.restart": 130}
    done = [*LINES, "finished step 60684 revolutions 0.12"]
    assert attempts.resume_step(_folder(tmp_path, sizes, done)) is None


def test_the_attempts_file_keeps_each_attempt_and_the_running_one_is_rewritten(
    tmp_path: Path,
) -> None:
    attempts.record(tmp_path, [], 60.0, 55.0)
    attempts.record(tmp_path, [], 120.0, 110.0)  # the next tick of the same attempt
    prior = attempts.earlier(tmp_path)
    assert prior == [{"wall_s": 120.0, "cpu_s": 110.0}]
    attempts.record(tmp_path, prior, 30.0, 29.0)
    assert [a["cpu_s"] for a in attempts.earlier(tmp_path)] == [110.0, 29.0]


def test_the_cpu_time_of_a_running_process_is_read_from_proc() -> None:
    t0 = os.times()
    while os.times().user - t0.user < 0.2:  # burn 0.2 s of user time
        pass
    now = os.times()
    own = now.user + now.system + now.children_user + now.children_system  # reaped children too
    assert attempts.process_cpu_s(os.getpid()) == pytest.approx(own, abs=0.05)


def _wait_for(check, timeout_s: float = 60.0) -> None:
    t0 = time.monotonic()
    while not check():
        assert time.monotonic() - t0 < timeout_s, "timed out"
        time.sleep(0.05)


def test_the_cpu_time_of_a_process_counts_its_descendants(tmp_path: Path) -> None:
    """As mpirun's ranks: a shell whose child burns CPU while the shell itself waits, counted
    while the child runs and after the shell has reaped it."""
    burn = "import time; t = time.process_time(); exec('while time.process_time() - t < {}: pass')"
    done = tmp_path / "done"
    # a child that burns 0.6 s, then the shell marks it done and waits
    script = f'{sys.executable} -c "{burn.format(0.6)}"; touch {done}; sleep 30'
    shell = subprocess.Popen(["sh", "-c", script])
    try:
        _wait_for(done.exists)
        assert 0.5 < attempts.process_cpu_s(shell.pid) < 1.0
    finally:
        shell.kill()
        shell.wait()
    # a child that burns 30 s: seen while it runs
    shell = subprocess.Popen(["sh", "-c", f'{sys.executable} -c "{burn.format(30)}"'])
    try:
        _wait_for(lambda: attempts.process_cpu_s(shell.pid) > 0.3)
    finally:
        subprocess.run(["pkill", "-P", str(shell.pid)])
        shell.wait()


def test_without_an_attempts_file_the_earlier_work_is_the_logs_loop_time_marked_as_such(
    tmp_path: Path,
) -> None:
    loop = "Loop time of {} on 1 procs for 100 steps with 557 atoms\n"
    (tmp_path / "log.liggghts").write_text(loop.format(2.5) + "text\n" + loop.format(4.0))
    assert attempts.earlier(tmp_path) == [{"wall_s": 6.5, "cpu_s": 6.5, "from_log": True}]
    attempts.record(tmp_path, attempts.earlier(tmp_path), 10.0, 9.0)
    assert attempts.earlier(tmp_path)[0]["from_log"] is True  # the mark survives a rewrite
    assert "from_log" not in attempts.earlier(tmp_path)[1]
