"""Long-run lifecycle of the drum cases: checkpoints, resume, run folders, errors that must not
vanish (docs/drum-cases.md "Long runs", "Run folders", "Errors").

The expectations are behavioural and independent of the code under test: a resumed run must
reproduce the uninterrupted one (its own dumps, bit for bit on one rank, 1e-12 relative on two);
a refused run must leave its folder byte-identical (SHA-256 of every file); every refusal is a
one-line "drum: ERROR:" message that reaches a redirected stdout file and the log.  Runs use the
`test` preset with short rotations (revolutions 0.006 = 3 checkpoints of 0.002 revolution).
"""

from __future__ import annotations

import hashlib
import math
import os
import random
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import drum_outputs as do
import numpy as np
import pytest

REVS = "0.0225"  # 3 checkpoints at 0.0075 revolution (1267 steps, ~0.3 s each at the cases' dt;
# 3 x 1267 >= the 3800 steps of the rotation, so the third chunk ends the run)
CKPT = "0.0075"


def _cmd(
    case: str,
    rundir: Path,
    *extra: str,
    np_ranks: int = 1,
    casedir: bool = True,
    preset: str = "test",
) -> list[str]:
    cmd = [
        str(do.liggghts_binary()),
        "-in",
        str(do.CASES / f"{case}.in"),
        "-var",
        "preset",
        preset,
        "-var",
        "rundir",
        str(rundir),
        "-var",
        "revolutions",
        REVS,
        "-var",
        "checkpoint_every_rev",
        CKPT,
        *extra,
    ]
    if casedir:
        cmd += ["-var", "casedir", str(do.CASES), "-var", "meshdir", str(do.MESHES)]
    if np_ranks > 1:
        cmd = [
            shutil.which("mpirun") or "mpirun",
            "--allow-run-as-root",
            "-np",
            str(np_ranks),
        ] + cmd
    return cmd


def _env() -> dict[str, str]:
    return dict(os.environ, OMPI_MCA_rmaps_base_oversubscribe="1", OMPI_MCA_mpi_yield_when_idle="1")


def _run(cmd: list[str], cwd: Path, timeout: float = 600) -> tuple[int, str]:
    """Run with stdout redirected to a file (as a batch job does); return (exit code, file text)."""
    cwd.mkdir(parents=True, exist_ok=True)
    out = cwd / "screen.txt"
    with out.open("w") as f:
        rc = subprocess.run(
            cmd, cwd=cwd, env=_env(), stdout=f, stderr=subprocess.STDOUT, timeout=timeout
        ).returncode
    return rc, out.read_text(errors="replace")


def _ok(cmd: list[str], cwd: Path) -> str:
    rc, text = _run(cmd, cwd)
    if rc != 0 or "ERROR" in text:
        raise RuntimeError(
            f"run failed (exit {rc}): {' '.join(cmd)}\n" + "\n".join(text.splitlines()[-30:])
        )
    return text


def _tree_hash(folder: Path) -> dict[str, str]:
    if not folder.exists():
        return {}
    return {
        str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def _outputs(rundir: Path) -> dict[str, bytes]:
    return {
        p.name: p.read_bytes()
        for p in sorted(rundir.iterdir())
        if p.name.startswith(("particles_", "pairs_", "mesh_"))
    }


def _checkpoints(rundir: Path) -> list[int]:
    return [
        int(ln.split()[2])
        for ln in (rundir / "checkpoints.txt").read_text().splitlines()
        if ln.startswith("checkpoint ")
    ]


def _bridges(pair_dump: Path) -> dict[tuple[int, int], float]:
    loc = do.read_dump(pair_dump).data
    keep = loc[:, 18] > 0.0  # lb_state
    ids = np.sort(loc[keep][:, 6:8].astype(np.int64), axis=1)
    return {(int(a), int(b)): float(v) for (a, b), v in zip(ids, loc[keep][:, 21])}


def _error_lines(text: str) -> list[str]:
    return [ln for ln in text.splitlines() if ln.startswith("drum: ERROR:")]


# ------------------------------------------------------------------ uninterrupted runs (a)
_A: dict[str, Path] = {}


def _uninterrupted(case: str, factory: pytest.TempPathFactory) -> Path:
    """The module's uninterrupted run of a case (run once, on first use)."""
    if case not in _A:
        work = factory.mktemp(f"{case}_a")
        _ok(_cmd(case, work / "run"), work)
        _A[case] = work / "run"
    return _A[case]


@pytest.fixture(scope="module", params=["drum_dry", "drum_wet"], ids=["dry", "wet"])
def run_a(request, tmp_path_factory) -> tuple[str, Path]:
    return request.param, _uninterrupted(request.param, tmp_path_factory)


def _resume_point(rundir: Path) -> tuple[int, str]:
    """(step, file) a resume must start from, by the rule of docs/drum-cases.md "Long runs": the
    newest checkpoints.txt line whose file exists with exactly the recorded size."""
    for ln in reversed((rundir / "checkpoints.txt").read_text().splitlines()):
        f = ln.split()
        whole = len(f) == 9 and f[0] == "checkpoint" and f[7] == "bytes"
        complete = whole and (rundir / f[6]).is_file()
        if complete and (rundir / f[6]).stat().st_size == int(f[8]):
            return int(f[2]), f[6]
    raise AssertionError(f"no complete checkpoint in {rundir}")


def test_checkpoints_alternate_and_finish(run_a):
    case, rundir = run_a
    lines = (rundir / "checkpoints.txt").read_text().splitlines()
    steps = _checkpoints(rundir)
    dt = do.log_timestep(rundir / "log.liggghts")
    period = do.froude_period(do.preset_value("test", "D"))
    n_ckpt, n_rot = round(float(CKPT) * period / dt), round(float(REVS) * period / dt)
    assert steps == [0, n_ckpt, 2 * n_ckpt, n_rot]
    files = [ln.split()[6] for ln in lines if ln.startswith("checkpoint ")]
    assert files == [
        "settled.restart",
        "checkpoint.1.restart",
        "checkpoint.0.restart",
        "checkpoint.1.restart",
    ]
    for ln in lines[-3:-1]:  # the two slot files hold the last two checkpoints, whole
        assert (rundir / ln.split()[6]).stat().st_size == int(ln.split()[8])
    assert lines[-1].split()[:3] == ["finished", "step", str(n_rot)]
    log = (rundir / "log.liggghts").read_text()
    assert log.count("drum: progress ") >= 40  # every 2 % of the rotation
    assert "drum: done" in log


def test_killed_run_resumes_bit_identical(run_a, tmp_path):
    """(b) SIGKILL at a random moment after the first rotation checkpoint, then -var resume 1:
    the run resumes from the newest complete checkpoint the killed run left (a rotation
    checkpoint, not the settled bed); every dump equals the uninterrupted run's, byte for byte
    (one rank); every bridge of (a) exists in (b) with the same volume; the log has one
    'resumed at step' segment line."""
    case, rundir_a = run_a
    rundir = tmp_path / "run"
    # a session of its own: the kill takes LIGGGHTS and the shell commands it runs (the case
    # records a checkpoint through `shell`), as a dying machine would; killing LIGGGHTS alone
    # would leave such a shell to append its line after the test has read the file
    proc = subprocess.Popen(
        _cmd(case, rundir),
        cwd=tmp_path,
        env=_env(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    # kill at a random moment of the second rotation chunk: wait for the first rotation
    # checkpoint, timing the chunk that led to it, then up to half a chunk more (two chunks are
    # left), whatever the speed of the machine and the contact loop
    deadline = time.time() + 600
    settled_at = None
    marker = rundir / "checkpoints.txt"
    while time.time() < deadline and proc.poll() is None:
        written = len(_checkpoints(rundir)) if marker.exists() else 0
        if written >= 1 and settled_at is None:
            settled_at = time.time()
        if written >= 2:
            break
        time.sleep(0.005)
    assert proc.poll() is None, "the run ended before it could be killed"
    chunk = time.time() - (settled_at or time.time())
    time.sleep(random.uniform(0.0, 0.5 * chunk))
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert "finished" not in (rundir / "checkpoints.txt").read_text()
    step, ckpt = _resume_point(rundir)
    assert step > 0  # killed after the first rotation checkpoint
    text = _ok(_cmd(case, rundir, "-var", "resume", "1"), tmp_path)
    resumed = re.search(r"^drum: resumed at step (\d+) of \d+ from (\S+)", text, re.M)
    assert resumed, text[-2000:]
    assert int(resumed.group(1)) == step and Path(resumed.group(2)).name == ckpt
    out_a, out_b = _outputs(rundir_a), _outputs(rundir)
    assert sorted(out_a) == sorted(out_b), "missing or extra dump steps after the resume"
    different = [name for name in out_a if out_a[name] != out_b[name]]
    assert different == []
    if case == "drum_wet":
        for pairs in sorted(rundir_a.glob("pairs_*.dump")):
            bridges = _bridges(pairs)
            assert bridges and _bridges(rundir / pairs.name) == bridges
    log = (rundir / "log.liggghts").read_text().splitlines()
    segments = [i for i, ln in enumerate(log) if ln.startswith("drum: resumed at step")]
    starts = [i for i, ln in enumerate(log) if ln.startswith("drum: new run in")]
    assert len(segments) == 1 and len(starts) == 1 and starts[0] < segments[0]


def _cut_back(src: Path, dst: Path, keep_step: int, truncate_newest: bool) -> None:
    """Copy a finished run folder and make it look killed after checkpoint keep_step: later
    checkpoint lines and outputs removed; with truncate_newest the next checkpoint's line stays
    and its file is cut in half (a checkpoint whose writing was interrupted)."""
    shutil.copytree(src, dst)
    lines = (dst / "checkpoints.txt").read_text().splitlines()
    kept = [ln for ln in lines if ln.startswith("checkpoint ") and int(ln.split()[2]) <= keep_step]
    newer = [ln for ln in lines if ln.startswith("checkpoint ") and int(ln.split()[2]) > keep_step]
    if truncate_newest:
        f = dst / newer[0].split()[6]
        f.write_bytes(f.read_bytes()[: f.stat().st_size // 2])
        kept.append(newer[0])
    (dst / "checkpoints.txt").write_text("\n".join(kept) + "\n")
    for p in dst.iterdir():
        if (
            p.name.startswith(("particles_", "pairs_", "mesh_"))
            and int(p.stem.split("_")[-1]) > keep_step
        ):
            p.unlink()


def test_interrupted_checkpoint_falls_back(run_a, tmp_path):
    """(c) The newest checkpoint file is incomplete (half its recorded size): the resume uses
    the previous complete one and the dumps again equal the uninterrupted run's."""
    case, rundir_a = run_a
    steps = _checkpoints(rundir_a)
    rundir = tmp_path / "run"
    # keep checkpoint 2 (file checkpoint.0.restart is still there), truncate checkpoint 3's file
    _cut_back(rundir_a, rundir, steps[2], truncate_newest=True)
    text = _ok(_cmd(case, rundir, "-var", "resume", "1"), tmp_path)
    assert f"drum: resumed at step {steps[2]} " in text
    out_a, out_b = _outputs(rundir_a), _outputs(rundir)
    assert sorted(out_a) == sorted(out_b)
    assert [n for n in out_a if out_a[n] != out_b[n]] == []


def test_two_ranks_resume_matches(drum_run, tmp_path):
    """Two ranks: the session's uninterrupted run (conftest, mpirun -np 2, 2 checkpoints) cut
    back to its first rotation checkpoint and resumed on 2 ranks: positions equal to 1e-12
    relative, the same bridges with the same volumes."""
    src = drum_run.rundir
    steps = _checkpoints(src)
    rundir = tmp_path / "run"
    _cut_back(src, rundir, steps[1], truncate_newest=False)
    cmd = [
        shutil.which("mpirun") or "mpirun",
        "--allow-run-as-root",
        "-np",
        "2",
        str(do.liggghts_binary()),
        "-in",
        str(do.CASES / f"{drum_run.case}.in"),
        "-var",
        "preset",
        "test",
        "-var",
        "rundir",
        str(rundir),
        "-var",
        "resume",
        "1",
        "-var",
        "casedir",
        str(do.CASES),
        "-var",
        "meshdir",
        str(do.MESHES),
        "-var",
        "model",
        os.environ.get("DRUM_TEST_MODEL", "lsd"),
        "-var",
        "walls",
        do.walls_of(drum_run.case, os.environ.get("DRUM_TEST_MODEL", "lsd")),
    ]
    _ok(cmd, tmp_path)
    parts = do.frames(src, "particles")
    assert [p.name for p in parts] == [p.name for p in do.frames(rundir, "particles")]
    for p in parts:
        a, b = do.read_dump(p), do.read_dump(rundir / p.name)
        np.testing.assert_array_equal(a.col("id"), b.col("id"))
        for c in ("x", "y", "z"):
            np.testing.assert_allclose(b.col(c), a.col(c), rtol=1e-12, atol=0)
    if drum_run.case == "drum_wet":
        for pairs in do.frames(src, "pairs"):
            assert _bridges(pairs) == _bridges(rundir / pairs.name)


# ------------------------------------------------------------------ refusals: nothing changes
def _refused(cmd: list[str], cwd: Path, folder: Path) -> str:
    before = _tree_hash(folder)
    rc, text = _run(cmd, cwd)
    assert rc != 0
    errors = _error_lines(text)
    assert len(errors) == 1, text[-2000:]
    assert _tree_hash(folder) == before, "a refused run changed its folder"
    # the message is also in the log of the invocation (cwd/log.liggghts: the run's own log
    # is not opened for a refused run)
    assert errors[0] in (cwd / "log.liggghts").read_text(errors="replace")
    return errors[0]


def test_resume_empty_folder_refused(tmp_path):
    rundir = tmp_path / "empty"
    rundir.mkdir()
    msg = _refused(_cmd("drum_dry", rundir, "-var", "resume", "1"), tmp_path / "cwd", rundir)
    assert "nothing to resume" in msg and "no run.params" in msg
    msg = _refused(
        _cmd("drum_dry", tmp_path / "absent", "-var", "resume", "1"),
        tmp_path / "cwd2",
        tmp_path / "absent",
    )
    assert "does not exist" in msg
    assert not (tmp_path / "absent").exists()


def test_resume_finished_refused(run_a, tmp_path):
    case, rundir = run_a
    msg = _refused(_cmd(case, rundir, "-var", "resume", "1"), tmp_path, rundir)
    assert "is finished" in msg


def test_resume_with_changed_parameter_refused(run_a, tmp_path):
    case, src = run_a
    rundir = tmp_path / "run"
    _cut_back(src, rundir, _checkpoints(src)[1], truncate_newest=False)
    msg = _refused(
        _cmd(case, rundir, "-var", "resume", "1", "-var", "mu_s", "0.5"), tmp_path / "cwd", rundir
    )
    assert "mu_s (run 0.35, now 0.5)" in msg
    # a value written differently but equal is the same parameter
    _ok(_cmd(case, rundir, "-var", "resume", "1", "-var", "mu_s", "0.350"), tmp_path / "cwd2")


def test_rerun_into_used_folder_refused_and_overwrite_starts_clean(run_a, tmp_path):
    case, src = run_a
    rundir = tmp_path / "run"
    shutil.copytree(src, rundir)
    msg = _refused(_cmd(case, rundir), tmp_path / "cwd", rundir)
    assert "is not empty" in msg and "-var overwrite 1" in msg and "-var resume 1" in msg
    # overwrite: the old outputs go; stopped early (bed not settled after 0.02 s) to stay cheap
    rc, text = _run(
        _cmd(
            case,
            rundir,
            "-var",
            "overwrite",
            "1",
            "-var",
            "settle_max_s",
            "0.02",
            "-var",
            "mu_s",
            "0.5",
        ),
        tmp_path / "cwd2",
    )
    assert rc != 0 and "drum: ERROR: bed not settled" in text
    assert not list(rundir.glob("particles_*")) and not (rundir / "checkpoints.txt").exists()
    assert "mu_s 0.5" in (rundir / "run.params").read_text().splitlines()
    assert "bed not settled" in (rundir / "log.liggghts").read_text()


def test_overwrite_refuses_a_folder_that_is_no_run(tmp_path):
    folder = tmp_path / "notes"
    folder.mkdir()
    (folder / "thesis.txt").write_text("keep me")
    msg = _refused(_cmd("drum_dry", folder, "-var", "overwrite", "1"), tmp_path / "cwd", folder)
    assert "no drum run folder" in msg


# ------------------------------------------------------------------ errors that must not vanish
def test_negative_diameter_named(tmp_path):
    msg = _refused(_cmd("drum_dry", tmp_path / "r", "-var", "D", "-1"), tmp_path, tmp_path / "r")
    assert msg.startswith("drum: ERROR: D = -1 m")


def test_missing_mesh_says_how_to_make_it(tmp_path):
    msg = _refused(
        _cmd("drum_dry", tmp_path / "r", "-var", "D", "0.05", "-var", "walls", "mesh"),
        tmp_path,
        tmp_path / "r",
    )
    assert "drum_D50_L15.stl" in msg and "make_drum_mesh.py --diameter 0.05" in msg
    assert not (tmp_path / "r").exists()


def test_unknown_walls_named(tmp_path):
    msg = _refused(
        _cmd("drum_dry", tmp_path / "r", "-var", "walls", "stl"), tmp_path, tmp_path / "r"
    )
    assert "walls = stl is unknown" in msg and "primitive" in msg and "mesh" in msg
    assert not (tmp_path / "r").exists()


def test_stock_wet_on_primitive_walls_refused_with_the_way_out(tmp_path):
    # stock easo/capillary/viscous crashes on primitive walls in LIGGGHTS 3.8.0
    msg = _refused(
        _cmd("drum_wet", tmp_path / "r", "-var", "model", "stock"), tmp_path, tmp_path / "r"
    )
    assert "walls = primitive with model stock, wet" in msg and "-var walls mesh" in msg
    assert not (tmp_path / "r").exists()


def test_paper_counts_switch_named(tmp_path):
    msg = _refused(
        _cmd("drum_dry", tmp_path / "r", "-var", "paper_counts", "2", preset="full"),
        tmp_path,
        tmp_path / "r",
    )
    assert "paper_counts = 2" in msg and "must be 1" in msg and "or 0" in msg
    assert not (tmp_path / "r").exists()


def test_paper_counts_scale_the_papers_counts_with_the_drum_area(tmp_path):
    # the paper: 92,847 small + 11,606 large beads in the 0.5 m drum; at fixed L the counts of
    # the same reading in a drum of diameter D are those times (D / 0.5 m)^2
    d = do.preset_value("test", "D")
    want = (round(92847 * (d / 0.5) ** 2), round(11606 * (d / 0.5) ** 2))
    text = _ok(_cmd("drum_dry", tmp_path / "r", "-var", "paper_counts", "1"), tmp_path)
    m = re.search(r"drum: D = \S+ m, L = \S+ m, N_small = (\d+), N_large = (\d+)", text)
    ins = re.search(r"drum: inserted (\d+) small \(of \d+\) and (\d+) large", text)
    assert m and ins, text[-2000:]
    assert (int(m.group(1)), int(m.group(2))) == want
    assert (int(ins.group(1)), int(ins.group(2))) == want


def test_absolute_input_from_another_folder_says_casedir(tmp_path):
    msg = _refused(_cmd("drum_dry", tmp_path / "r", casedir=False), tmp_path, tmp_path / "r")
    assert "-var casedir" in msg


def test_unknown_preset_named(tmp_path):
    msg = _refused(_cmd("drum_dry", tmp_path / "r", preset="huge"), tmp_path, tmp_path / "r")
    assert "preset huge is unknown" in msg


def test_timestep_check_runs_before_filling(tmp_path):
    """The wet run's time-step check runs before anything is inserted; at twice the viscosity it
    does not stop the run: the bridge's viscous force is implicit and has no check term. The
    model reports its dashpot number c dt/m*, c = 6 pi mu R*^2 / d_min, here beyond the explicit
    limit 2 at the walls: for the paper's 2 mm glass beads (2500 kg/m^3) and d_min = 10 um,
    bead pairs (R* = r/2, m* = m/2) 6 pi mu r^2 dt / (2 d_min m), a wall (R* = r, m* = m) twice
    that."""
    rc, text = _run(
        _cmd("drum_wet", tmp_path / "r", "-var", "viscosity", "0.2", "-var", "revolutions", "0"),
        tmp_path,
    )
    assert rc == 0, text[-2000:]
    check = text.find("check/timestep/lsd: dt =")
    inserted = text.find("drum: inserted")
    assert 0 <= check < inserted
    r, mu, d_min = 1e-3, 0.2, 1e-5
    m = 2500.0 * 4.0 / 3.0 * math.pi * r**3
    pair = (
        6.0
        * math.pi
        * mu
        * r**2
        * do.log_timestep(tmp_path / "r" / "log.liggghts")
        / (2.0 * d_min * m)
    )
    reports = re.findall(
        r"^cohesion liquid_bridge viscous term: .* c\*dt/m\* = (\S+) \(types \d+-\d+( = wall)?\)",
        text,
        re.M,
    )
    assert {bool(w) for _, w in reports} == {False, True}, text[-2000:]
    for value, wall in reports:  # printed to 3 digits
        assert float(value) == pytest.approx(2.0 * pair if wall else pair, rel=3e-3)
    assert pair < 2.0 < 2.0 * pair  # the wall's beyond the explicit limit, and the run went on


def test_vtk_on_a_build_without_vtk_refused_with_the_way_out(tmp_path, liggghts_build):
    """-var vtk 1 (dump custom/vtk) on a build without VTK: refused before anything is filled,
    naming the cause and drumpost vtk."""
    if liggghts_build.vtk:
        pytest.skip(liggghts_build.vtk_reason())
    msg = _refused(_cmd("drum_wet", tmp_path / "r", "-var", "vtk", "1"), tmp_path, tmp_path / "r")
    assert msg.startswith("drum: ERROR: vtk = 1: this LIGGGHTS is built without VTK")
    assert "libvtk9-dev" in msg and "-var vtk 0" in msg and "drumpost vtk RUNFOLDER" in msg
    assert not (tmp_path / "r").exists()


def test_vtk_on_a_build_with_vtk_writes_the_particle_vtu(tmp_path, liggghts_build):
    """-var vtk 1 on a build with VTK: every particle dump has its .vtu twin (same particles)."""
    if not liggghts_build.vtk:
        pytest.skip(liggghts_build.no_vtk_reason())
    import meshio

    rundir = tmp_path / "r"
    _ok(_cmd("drum_dry", rundir, "-var", "vtk", "1", "-var", "walls", "primitive"), tmp_path)
    dumps = do.frames(rundir, "particles")
    assert dumps
    for p in dumps:
        fr = do.read_dump(p)
        m = meshio.read(p.with_suffix(".vtu"))
        order = np.argsort(m.point_data["id"])
        np.testing.assert_array_equal(m.point_data["id"][order], fr.col("id"))
        xyz = np.column_stack([fr.col("x"), fr.col("y"), fr.col("z")])
        np.testing.assert_allclose(m.points[order], xyz, rtol=1e-5, atol=1e-9)


# ------------------------------------------------------------------ job chain (local loop)
def test_chain_killed_and_restarted_finishes_like_one_run(tmp_path, tmp_path_factory):
    """cases/drum_chain.sh killed (its whole process group, SIGKILL) after the first rotation
    checkpoint and started again resumes from the newest complete checkpoint the killed chain
    left and continues the run to its end, with the dumps of an uninterrupted run; started once
    more on the finished run it stops at once, changing nothing."""
    rundir_a = _uninterrupted("drum_dry", tmp_path_factory)
    rundir = tmp_path / "run"
    chain = [
        "sh",
        str(do.CASES / "drum_chain.sh"),
        str(do.CASES / "drum_dry.in"),
        *_cmd("drum_dry", rundir)[3:],
    ]
    env = dict(_env(), LIGGGHTS_BIN=str(do.liggghts_binary()))
    proc = subprocess.Popen(
        chain,
        cwd=tmp_path,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    deadline = time.time() + 600
    while time.time() < deadline and proc.poll() is None:
        if (rundir / "checkpoints.txt").exists() and len(_checkpoints(rundir)) >= 2:
            break
        time.sleep(0.1)
    assert proc.poll() is None, "the chain ended before it could be killed"
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert "finished" not in (rundir / "checkpoints.txt").read_text()
    step, ckpt = _resume_point(rundir)
    assert step > 0  # killed after the first rotation checkpoint
    done = subprocess.run(chain, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-2000:]
    assert "segment 1 (resumable)" in done.stdout and "is finished" in done.stdout
    resumed = re.findall(r"^drum: resumed at step (\d+) of \d+ from (\S+)", done.stdout, re.M)
    assert [(int(n), Path(f).name) for n, f in resumed] == [(step, ckpt)], done.stdout[-2000:]
    out_a, out_b = _outputs(rundir_a), _outputs(rundir)
    assert sorted(out_a) == sorted(out_b)
    assert [n for n in out_a if out_a[n] != out_b[n]] == []
    before = _tree_hash(rundir)
    again = subprocess.run(chain, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60)
    assert again.returncode == 0 and "segment" not in again.stdout and "is finished" in again.stdout
    assert _tree_hash(rundir) == before


def test_drum_too_small_for_the_counts_stops_with_the_message(tmp_path):
    """More beads than the half-drum holds: the insertion's message and a clean stop (exit 1,
    no 'Divide by 0' after it), on the redirected screen and in the run's log."""
    rundir = tmp_path / "r"
    rc, text = _run(
        _cmd("drum_dry", rundir, "-var", "N_small", "2000", "-var", "fill_maxattempt", "50"),
        tmp_path,
    )
    assert rc != 0
    errors = _error_lines(text)
    assert len(errors) == 1 and "insertion did not place the exact particle counts" in errors[0]
    assert "Divide by 0" not in text
    assert errors[0] in (rundir / "log.liggghts").read_text()
