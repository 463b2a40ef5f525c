"""S(t) read by worker processes (drumpost/parallel.py) is S(t) read in one process.

Expectations: the paper's separated start has S0 = sqrt(a (1 - a)) (every cell holds one
species; a = the large beads' share of the solid volume), and with or without workers the rows,
the warnings and the errors are the same.
"""

from __future__ import annotations

import gzip
import math
from pathlib import Path

import numpy as np
import pytest
from drumpost_testdata import separated_bed, write_particles

from drumpost.errors import DumpFormatError, OptionError, TruncatedFrameWarning
from drumpost.series import segregation_series

N_FILES = 9  # at least 8 files: the default uses workers on more than one core


def _run(tmp_path: Path, n_large: int = 60, n_small: int = 480) -> list[Path]:
    rng = np.random.default_rng(7)
    pos, radius, types = separated_bed(n_large, n_small, rng)
    paths = []
    for k in range(N_FILES):
        paths.append(
            write_particles(
                tmp_path / f"particles_{1000 * k}.dump.gz", [(1000 * k, pos, radius, types)]
            )
        )
    return paths


def _series(paths, jobs: str, monkeypatch) -> list[dict]:
    monkeypatch.setenv("DRUMPOST_JOBS", jobs)
    return segregation_series(paths, progress=False).rows


def test_workers_give_the_rows_of_one_process(tmp_path: Path, monkeypatch) -> None:
    paths = _run(tmp_path)
    one = _series(paths, "1", monkeypatch)
    assert _series(paths, "3", monkeypatch) == one
    a = 60 * 8.0 / (60 * 8.0 + 480 * 1.0)  # solid volumes of 60 large (r^3 = 8) and 480 small
    assert [r["step"] for r in one] == [1000 * k for k in range(N_FILES)]
    assert all(r["S"] == pytest.approx(math.sqrt(a * (1 - a)), rel=1e-9) for r in one)


def test_a_warning_of_a_worker_is_the_warning_of_one_process(tmp_path: Path, monkeypatch) -> None:
    paths = _run(tmp_path)
    cut = paths[4].with_name("particles_4000.dump")
    text = gzip.decompress(paths[4].read_bytes()).decode()
    paths[4].unlink()
    cut.write_text(text.rsplit("\n", 3)[0] + "\n")  # the frame loses its last lines
    paths[4] = cut
    for jobs in ("1", "3"):
        with pytest.warns(TruncatedFrameWarning, match="particles_4000.dump"):
            rows = _series(paths, jobs, monkeypatch)
        assert [r["step"] for r in rows] == [1000 * k for k in range(N_FILES) if k != 4]


def test_an_error_of_a_worker_is_the_error_of_one_process(tmp_path: Path, monkeypatch) -> None:
    paths = _run(tmp_path)
    bad = paths[6].with_name("particles_6000.dump")
    text = gzip.decompress(paths[6].read_bytes()).decode().splitlines()
    text[12] = text[12].replace(text[12].split()[3], "x0.1", 1)  # a garbage value
    paths[6].unlink()
    bad.write_text("\n".join(text) + "\n")
    paths[6] = bad
    msgs = []
    for jobs in ("1", "3"):
        with pytest.raises(DumpFormatError) as err:
            _series(paths, jobs, monkeypatch)
        msgs.append(str(err.value))
    assert msgs[0] == msgs[1] and "particles_6000.dump:13" in msgs[0]


@pytest.mark.parametrize("value", ["0", "two", "-1"])
def test_bad_jobs_setting_is_refused(tmp_path: Path, monkeypatch, value: str) -> None:
    with pytest.raises(OptionError, match="DRUMPOST_JOBS"):
        _series(_run(tmp_path), value, monkeypatch)
