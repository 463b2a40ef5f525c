"""Smoke test of `studies run` (python -m studies): a 2-member study of the `test` preset drum
(0.002 revolution) runs, writes complete member results with the requested time step, does
not rerun finished members, a member whose runner is stopped before its first checkpoint ends
with it and restarts cleanly, and an interrupted member with a checkpoint resumes from it.

The time step is checked against the closed form written here from docs/stability.md
(t_crit = 2/omega0 (sqrt(1+zeta^2) - zeta) of the small-small normal spring-dashpot, e = 0.95,
k_n = 1000 N/m x D / 0.5 m) and against the critical step the C++ check prints."""

from __future__ import annotations

import gzip
import json
import math
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
BINARY = Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts"))
D, REVS = 0.04, 0.002
CONFIG = f"""
seed_pairs = [[15485863, 32452843]]
[studies.smoke]
preset = "test"
D = {D}
revolutions = {REVS}
cases = ["dry"]
settings = [[0.2, 1.0], [0.3, 1.0]]
seeds = 1
cell = "auto"
"""


def t_crit_small_pair(kn: float) -> float:
    m = 0.5 * 2500.0 * math.pi / 6.0 * 0.002**3  # m* of two 2 mm glass beads [kg]
    zeta = -math.log(0.95) / math.sqrt(math.pi**2 + math.log(0.95) ** 2)
    return 2.0 / math.sqrt(kn / m) * (math.sqrt(1.0 + zeta**2) - zeta)


def _command(tmp: Path, *extra: str) -> list[str]:
    return [
        sys.executable,
        "-m",
        "studies",
        "--config",
        str(tmp / "studies.toml"),
        "--runs",
        str(tmp / "runs"),
        "--results",
        str(tmp / "results"),
        "run",
        "smoke",
        "--binary",
        str(BINARY),
        "--casedir",
        str(REPO / "cases"),
        "--figures",
        str(tmp / "fig"),
        "--nice",
        "0",
        *extra,
    ]


def _run(tmp: Path, *extra: str) -> subprocess.CompletedProcess:
    proc = subprocess.run(_command(tmp, *extra), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc


@pytest.fixture(scope="module")
def study(tmp_path_factory: pytest.TempPathFactory) -> Path:
    if not BINARY.exists():
        raise FileNotFoundError(f"{BINARY} not found: run `make build` or set LIGGGHTS_BIN")
    tmp = tmp_path_factory.mktemp("ensemble")
    (tmp / "studies.toml").write_text(CONFIG)
    _run(tmp)
    return tmp


def _member(tmp: Path, name: str) -> dict:
    return json.loads((tmp / "results" / "smoke" / name / "member.json").read_text())


def test_members_run_at_the_requested_fraction_of_the_critical_step(study: Path) -> None:
    kn = 1000.0 * D / 0.5
    period = 60.0 * math.sqrt(D / 0.5)
    for f in (0.2, 0.3):
        r = _member(study, f"dry_f{f:g}_k1_s1")
        assert r["status"] == "complete"
        assert r["kn"] == pytest.approx(kn, rel=1e-9)
        assert r["dt"] == pytest.approx(f * t_crit_small_pair(kn), rel=1e-5)
        assert r["check_dt_over_tcrit"] == pytest.approx(f, rel=1e-4)
        assert r["rotation_steps"] == round(REVS * period / r["dt"])
        assert len(r["binary_sha256"]) == 64 and r["cpu_s"] > 0.0
        assert 0.0 < r["overlap_mean_rel"] < r["overlap_max_rel"] < 0.5
    # the check's limit is dt <= 0.2 t_crit: the setting at the limit passes it ("ok"), above
    # it the run continues with a warning (dt_check_warn yes)
    at_limit = _member(study, "dry_f0.2_k1_s1")["check_line"]
    assert "(allowed 0.2)" in at_limit and at_limit.endswith(": ok"), at_limit
    assert "EXCEEDED" not in at_limit
    assert "EXCEEDED" in _member(study, "dry_f0.3_k1_s1")["check_line"]


def test_aggregates_list_every_setting_with_the_reference_first(study: Path) -> None:
    lines = (study / "results" / "smoke" / "dry_settings.csv").read_text().splitlines()
    assert [ln.split(",")[1] for ln in lines[1:]] == ["f0.2_k1", "f0.3_k1"]
    assert (study / "fig" / "ensemble_smoke_dry.png").stat().st_size > 10_000


def test_a_finished_run_whose_result_is_missing_is_collected_without_running_again(
    study: Path,
) -> None:
    res = study / "results" / "smoke" / "dry_f0.2_k1_s1"
    cpu = _member(study, "dry_f0.2_k1_s1")["cpu_s"]
    shutil.rmtree(res)
    out = _run(study).stdout
    assert "dry_f0.2_k1_s1: LIGGGHTS run finished earlier" in out
    assert "removing the run folder" not in out
    assert _member(study, "dry_f0.2_k1_s1")["cpu_s"] == cpu


def _processes_writing_into(folder: Path) -> list[int]:
    pids = []
    for proc in Path("/proc").iterdir():
        try:
            if proc.name.isdigit() and str(folder) in (proc / "cmdline").read_bytes().decode(
                errors="replace"
            ):
                pids.append(int(proc.name))
        except OSError:
            continue
    return pids


def test_a_stopped_runner_takes_its_member_along_and_the_member_restarts_cleanly(
    study: Path,
) -> None:
    keep = study / "results" / "smoke" / "dry_f0.2_k1_s1" / "member.json"
    before = keep.stat().st_mtime_ns
    shutil.rmtree(study / "results" / "smoke" / "dry_f0.3_k1_s1")
    rundir = study / "runs" / "smoke" / "dry_f0.3_k1_s1"
    (rundir / "run.json").unlink()  # as if LIGGGHTS had not ended
    log = study / "runs" / "smoke" / "ensemble.log"
    proc = subprocess.Popen(
        _command(study), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    removing = "dry_f0.3_k1_s1: removing the run folder of an unfinished attempt"
    deadline = time.monotonic() + 120

    def member_started() -> bool:
        return log.read_text().count(removing) == 1 and (rundir / "log.liggghts").exists()

    try:
        while time.monotonic() < deadline and proc.poll() is None and not member_started():
            time.sleep(0.2)
        # the signal must reach a runner whose member's LIGGGHTS is running (not one that has
        # not started it yet, or has ended): else the rest would test nothing
        assert member_started(), "the member's LIGGGHTS did not start within 120 s"
        assert proc.poll() is None, "the runner ended before it could be stopped"
        assert _processes_writing_into(rundir) != []
    except AssertionError:
        proc.terminate()  # leave no runner behind (it holds the study's lock)
        proc.wait(timeout=60)
        raise
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=60) == 1
    assert "runner stopped by signal 15" in log.read_text()
    assert _processes_writing_into(rundir) == []
    out = _run(study).stdout
    assert "1 finished, 1 to run" in out
    assert removing in out
    assert keep.stat().st_mtime_ns == before
    assert _member(study, "dry_f0.3_k1_s1")["status"] == "complete"
    assert "0 to run" in _run(study).stdout


def test_an_interrupted_member_resumes_from_its_checkpoint_and_ends_as_if_uninterrupted(
    study: Path,
) -> None:
    """Cut a finished member back to an interrupted attempt with only its step-0 checkpoint
    (the settled bed): the runner resumes it instead of starting again, its S(t) equals the
    uninterrupted run's (the cases' resume is bit-identical, docs/drum-cases.md), its steps are
    counted once and its CPU time is the sum of both attempts."""
    name = "dry_f0.2_k1_s1"
    first = _member(study, name)
    s_uninterrupted = (study / "results" / "smoke" / name / "S.csv").read_text()
    rundir = study / "runs" / "smoke" / name
    ckpt = rundir / "checkpoints.txt"
    lines = ckpt.read_text().splitlines()
    assert lines[0].startswith("checkpoint step 0 ") and lines[-1].startswith("finished")
    ckpt.write_text(lines[0] + "\n")
    (rundir / "run.json").unlink()
    shutil.rmtree(study / "results" / "smoke" / name)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = _run(study).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    os_cpu = (after.ru_utime + after.ru_stime) - (children.ru_utime + children.ru_stime)
    assert f"{name}: resuming the unfinished attempt from its checkpoint at step 0" in out
    assert "removing the run folder" not in out
    again = _member(study, name)
    assert again["status"] == "complete" and again["attempts"] == 2
    assert again["rotation_steps"] == first["rotation_steps"]
    # the cost of both attempts: the first is the one its result reported, the second at most
    # what the OS counted for the runner and its processes during the rerun
    rows = json.loads((rundir / "attempts.json").read_text())["attempts"]
    assert len(rows) == 2 and rows[0]["cpu_s"] == first["cpu_s"]
    assert 0.0 < rows[1]["cpu_s"] <= os_cpu + 0.01, (rows, os_cpu)
    assert again["cpu_s"] == pytest.approx(first["cpu_s"] + rows[1]["cpu_s"], rel=1e-12)
    assert (study / "results" / "smoke" / name / "S.csv").read_text() == s_uninterrupted
    assert "drum: resumed at step 0 of" in (rundir / "log.liggghts").read_text()


# A member on two MPI ranks that keeps particle frames (the paper drum's study): the test
# preset's 0.01 revolution writes a frame every 1/300 revolution (steps 0, 563, 1126, 1689).
CONFIG_RANKS = """
seed_pairs = [[15485863, 32452843]]
[studies.smoke]
preset = "test"
D = 0.04
revolutions = 0.01
cases = ["dry"]
settings = [[0.2, 1.0]]
seeds = 1
cell = "auto"
ranks = 2
keep_frames = [0.0, 0.004]
"""


def test_a_member_on_two_ranks_keeps_its_frames_and_a_final_status(tmp_path: Path) -> None:
    if not BINARY.exists():
        raise FileNotFoundError(f"{BINARY} not found: run `make build` or set LIGGGHTS_BIN")
    (tmp_path / "studies.toml").write_text(CONFIG_RANKS)
    _run(tmp_path, "--tick", "1")
    res = tmp_path / "results" / "smoke" / "dry_f0.2_k1_s1"
    member = json.loads((res / "member.json").read_text())
    assert member["status"] == "complete"
    assert member["command"][0] == "mpirun" and member["command"][-2:] != ["-np", "2"]
    assert (
        "-np" in member["command"] and member["command"][member["command"].index("-np") + 1] == "2"
    )
    log = (tmp_path / "runs" / "smoke" / "dry_f0.2_k1_s1" / "log.liggghts").read_text()
    assert "on 2 procs" in log
    status = json.loads((res / "status.json").read_text())
    assert status["state"] == "complete" and status["revolutions"] == 0.01
    assert status["cpu_s"] == member["cpu_s"]
    # the frames nearest to 0 and 0.004 revolution, from the run's own schedule
    rundir = tmp_path / "runs" / "smoke" / "dry_f0.2_k1_s1"
    m = re.search(r"^drum: period T = \S+ s .*?, (\S+) revolutions = (\d+) steps", log, re.M)
    per_rev = int(m.group(2)) / float(m.group(1))
    steps = sorted(int(p.name.split("_")[1].split(".")[0]) for p in rundir.glob("particles_*"))
    nearest = min(steps, key=lambda st: abs(st - 0.004 * per_rev))
    kept = sorted(p.name for p in (res / "frames").iterdir())
    assert kept == sorted(["particles_0.dump.gz", f"particles_{nearest}.dump.gz"])
    with gzip.open(res / "frames" / f"particles_{nearest}.dump.gz", "rt") as fh:
        head = [next(fh) for _ in range(4)]
    assert head[0].startswith("ITEM: TIMESTEP") and head[1].strip() == str(nearest)
    assert int(head[3]) == 557  # every bead of the test drum
