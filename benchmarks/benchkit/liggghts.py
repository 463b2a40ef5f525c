"""Run one LIGGGHTS scene (optionally under mpirun or valgrind) and parse its timing."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Sequence

REPO = Path(__file__).resolve().parents[2]
SCENES = REPO / "benchmarks" / "scenes"

_LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
_PART = re.compile(r"^(Pair|Neigh|Comm|Outpt|Other|Modify)\s+time \(%\) = ([0-9.eE+-]+)", re.M)
_BUILDS = re.compile(r"Neighbor list builds = (\d+)")
_NEIGHS = re.compile(r"Total # of neighbors = (\d+)")
_NLOCAL = re.compile(r"^Nlocal:\s+([0-9.eE+-]+) ave ([0-9.eE+-]+) max ([0-9.eE+-]+) min", re.M)


class LiggghtsError(RuntimeError):
    """A LIGGGHTS run failed; the message carries the end of its output."""


@dataclass
class RunResult:
    loop_time: float  # LIGGGHTS "Loop time" of the last run [s] (wall)
    steps: int
    atoms: int
    procs: int
    wall: float  # wall time of the whole process [s]
    cpu: float  # user + sys CPU of the process and its children [s]
    parts: dict[str, float] = field(default_factory=dict)  # Pair/Neigh/Comm/... of the last run [s]
    neigh_builds: int = 0
    neighbors: int = 0
    imbalance: float = 1.0  # max/ave atoms per rank at the end of the last run


def liggghts_binary() -> Path:
    return Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts"))


def mpi_env() -> dict[str, str]:
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    return env


def command(
    binary: Path,
    script: Path,
    variables: Mapping[str, object],
    np: int = 1,
    log: Path | None = None,
    wrapper: Sequence[str] = (),
) -> list[str]:
    cmd: list[str] = []
    if np > 1:
        mpirun = shutil.which("mpirun")
        if mpirun is None:
            raise FileNotFoundError("mpirun not found (Debian package openmpi-bin)")
        cmd += [mpirun, "--allow-run-as-root", "-np", str(np)]
    cmd += ["nice", "-n", "5"]  # the machine is shared: heavy jobs run niced
    # screen output goes to the pipe, line-buffered (stdbuf): an error that ends in MPI_Abort
    # would otherwise lose its message ("-screen none" crashes some fixes: NULL screen).
    # stdbuf comes before a wrapper (valgrind), which must exec LIGGGHTS itself.
    cmd += ["stdbuf", "-oL", "-eL"]
    cmd += list(wrapper)
    cmd += [str(binary), "-echo", "none", "-log", str(log or "none"), "-in", str(script)]
    for k, v in variables.items():
        cmd += ["-var", str(k), str(v)]
    return cmd


def parse_log(text: str) -> dict[str, object]:
    """Timing of the last `run` in a LIGGGHTS log."""
    loops = list(_LOOP.finditer(text))
    if not loops:
        raise LiggghtsError("no 'Loop time' line in the log")
    last = loops[-1]
    tail = text[last.start() :]
    parts = {m.group(1): float(m.group(2)) for m in _PART.finditer(tail)}
    builds = _BUILDS.search(tail)
    neighs = _NEIGHS.search(tail)
    return {
        "loop_time": float(last.group(1)),
        "procs": int(last.group(2)),
        "steps": int(last.group(3)),
        "atoms": int(last.group(4)),
        "parts": parts,
        "neigh_builds": int(builds.group(1)) if builds else 0,
        "neighbors": int(neighs.group(1)) if neighs else 0,
        "imbalance": (float(nl.group(2)) / max(float(nl.group(1)), 1e-300))
        if (nl := _NLOCAL.search(tail))
        else 1.0,
    }


def run_scene(
    script: Path,
    variables: Mapping[str, object],
    workdir: Path,
    np: int = 1,
    binary: Path | None = None,
    timeout: float = 7200.0,
    wrapper: Sequence[str] = (),
    parse: bool = True,
) -> RunResult | None:
    """Run a scene in workdir; return the parsed timing of its last run (None if parse=False)."""
    workdir.mkdir(parents=True, exist_ok=True)
    binary = binary or liggghts_binary()
    if not binary.exists():
        raise FileNotFoundError(
            f"LIGGGHTS binary {binary} not found: run `make build` or set LIGGGHTS_BIN"
        )
    log = workdir / "log.liggghts"
    cmd = command(binary, script, variables, np=np, log=log, wrapper=wrapper)
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        cmd,
        cwd=REPO,
        env=mpi_env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        errors="replace",
    )
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired as exc:
        proc.kill()
        out, _ = proc.communicate()
        raise LiggghtsError(f"timeout after {timeout} s: {' '.join(cmd)}") from exc
    wall = time.perf_counter() - t0
    # rusage of the finished child (and of everything it waited for, e.g. MPI ranks)
    cpu = _child_cpu(proc)
    text = log.read_text(errors="replace") if log.exists() else ""
    if proc.returncode != 0:
        err = [ln for ln in (text + "\n" + out).splitlines() if "ERROR" in ln]
        raise LiggghtsError(
            f"exit {proc.returncode}: {' '.join(cmd)}\n"
            + "\n".join(err[-3:] or out.splitlines()[-15:])
            + "\n"
            + out[-1500:]
        )
    if not parse:
        return None
    p = parse_log(text)
    return RunResult(
        loop_time=p["loop_time"],
        steps=p["steps"],
        atoms=p["atoms"],
        procs=p["procs"],
        wall=wall,
        cpu=cpu,
        parts=p["parts"],
        neigh_builds=p["neigh_builds"],
        neighbors=p["neighbors"],
        imbalance=p["imbalance"],
    )


_last_children_cpu = [0.0]


def _child_cpu(proc: subprocess.Popen) -> float:
    """CPU seconds (user + sys) used by proc and its descendants since the previous call."""
    import resource

    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    total = ru.ru_utime + ru.ru_stime
    delta = total - _last_children_cpu[0]
    _last_children_cpu[0] = total
    return delta
