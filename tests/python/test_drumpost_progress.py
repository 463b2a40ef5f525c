"""Progress lines for logs: done/total, rate and ETA, none for short phases, no bar characters
when stderr is not a terminal."""

from __future__ import annotations

import io

from drumpost import progress
from drumpost.progress import Progress


class Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def test_lines_with_done_total_rate_and_eta_in_a_redirected_stream():
    clock, out = Clock(), io.StringIO()
    with Progress(40, "S(t) dry", "files", stream=out, clock=clock) as bar:
        for _ in range(40):
            clock.t += 0.5  # 2 files per second
            bar.update()
    lines = out.getvalue().splitlines()
    # first line after FIRST_AFTER s (6 files at 3 s), then one every EVERY s (20 files)
    assert lines[0] == "drumpost: S(t) dry: 6/40 files (15 %), 2 files/s, ETA 17 s"
    assert lines[1] == "drumpost: S(t) dry: 26/40 files (65 %), 2 files/s, ETA 7 s"
    assert lines[-1] == "drumpost: S(t) dry: 40 files in 20 s"
    assert "\r" not in out.getvalue() and progress.FIRST_AFTER == 3.0


def test_short_phase_and_disabled_progress_print_nothing():
    clock, out = Clock(), io.StringIO()
    with Progress(10, "pictures dry", "pictures", stream=out, clock=clock) as bar:
        for _ in range(10):
            clock.t += 0.2  # 2 s in all
            bar.update()
    with Progress(10, "quiet", stream=out, clock=clock, enabled=False) as bar:
        for _ in range(10):
            clock.t += 10
            bar.update()
    assert out.getvalue() == ""


def test_unknown_total_gives_count_and_rate():
    clock, out = Clock(), io.StringIO()
    bar = Progress(None, "animation a.gif", "frames", stream=out, clock=clock)
    clock.t += 4
    bar.update(8)
    bar.close()
    assert out.getvalue().splitlines() == [
        "drumpost: animation a.gif: 8 frames, 2 frames/s",
        "drumpost: animation a.gif: 8 frames in 4 s",
    ]
