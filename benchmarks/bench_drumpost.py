#!/usr/bin/env python3
"""Benchmark (not a test): read one 104,453-particle frame and compute S (Gao et al. 2011, Eq. 5-7).

The frame has the paper's particle counts (11,606 of 4 mm + 92,847 of 2 mm) at random positions
in a 40 %-filled 500 mm drum, written as LIGGGHTS writes ``dump custom`` (columns id type radius
x y z vx vy vz c_ncont, numbers as %g like LIGGGHTS), plain and gzipped. Prints the best of N
repetitions of each step.

    .venv/bin/python benchmarks/bench_drumpost.py [--repeat 5] [--picture]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from drumpost.dumpio import read_text_frames
from drumpost.particles import GEOMETRY_COLUMNS, iter_particle_frames
from drumpost.segregation import segregation_of_frame
from drumpost.writers import write_text_dump

N_LARGE, N_SMALL = 11606, 92847


def make_frame(rng: np.random.Generator) -> np.ndarray:
    n = N_LARGE + N_SMALL
    R, fill = 0.25, 0.4
    ts = np.linspace(0, 2 * np.pi, 100001)
    t = ts[np.argmin(np.abs((ts - np.sin(ts)) / (2 * np.pi) - fill))]
    h = R * np.cos(t / 2)
    pts = np.empty((0, 2))
    while pts.shape[0] < n:
        x = rng.uniform(-R, R, 3 * n)
        z = rng.uniform(-R, -h, 3 * n)
        ok = x * x + z * z < (R - 0.002) ** 2
        pts = np.vstack([pts, np.column_stack([x, z])[ok]])
    pts = pts[:n]
    radius = np.concatenate([np.full(N_LARGE, 0.002), np.full(N_SMALL, 0.001)])
    types = np.concatenate([np.ones(N_LARGE), np.full(N_SMALL, 2)])
    y = rng.uniform(-0.0055, 0.0055, n)
    v = rng.normal(0, 0.05, (n, 3))
    return np.column_stack(
        [np.arange(1, n + 1), types, radius, pts[:, 0], y, pts[:, 1], v, rng.integers(0, 8, n)]
    )


CPU: dict = {}


def best(fn, repeat: int) -> float:
    """Best wall time of ``repeat`` calls; the CPU time of that call is kept in CPU[fn]."""
    ts = []
    for _ in range(repeat):
        c0, t0 = time.process_time(), time.perf_counter()
        fn()
        ts.append((time.perf_counter() - t0, time.process_time() - c0))
    wall, cpu = min(ts)
    CPU["last"] = cpu
    return wall


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--picture", action="store_true", help="also time one snapshot PNG")
    a = ap.parse_args()
    rng = np.random.default_rng(2011)
    table = make_frame(rng)
    cols = ["id", "type", "radius", "x", "y", "z", "vx", "vy", "vz", "c_ncont"]
    with tempfile.TemporaryDirectory() as td:
        plain = write_text_dump(
            Path(td) / "particles_0.dump",
            [{"step": 0, "columns": cols, "data": table}],
            float_format="%g",
        )
        gz = write_text_dump(
            Path(td) / "particles_0.dump.gz",
            [{"step": 0, "columns": cols, "data": table}],
            float_format="%g",
        )
        print(
            f"frame: {table.shape[0]} particles, {plain.stat().st_size / 1e6:.1f} MB text, "
            f"{gz.stat().st_size / 1e6:.1f} MB gzip"
        )
        t_parse = best(lambda: read_text_frames(plain), a.repeat)
        c_parse = CPU["last"]
        t_parse_gz = best(lambda: read_text_frames(gz), a.repeat)
        c_parse_gz = CPU["last"]
        frame = next(iter_particle_frames([plain]))
        t_s = best(lambda: segregation_of_frame(frame).index(), a.repeat)
        c_s = CPU["last"]
        t_all = best(
            lambda: segregation_of_frame(next(iter_particle_frames([plain]))).index(), a.repeat
        )
        c_all = CPU["last"]
        t_geo = best(
            lambda: segregation_of_frame(
                next(iter_particle_frames([plain], columns=GEOMETRY_COLUMNS))
            ).index(),
            a.repeat,
        )
        c_geo = CPU["last"]
        S = segregation_of_frame(frame).index()
        print(f"{'step':24s} {'wall ms':>8s} {'cpu ms':>8s}   (best of {a.repeat})")
        print(f"{'parse text frame':24s} {t_parse * 1e3:8.1f} {c_parse * 1e3:8.1f}")
        print(f"{'parse gzip frame':24s} {t_parse_gz * 1e3:8.1f} {c_parse_gz * 1e3:8.1f}")
        print(f"{'S of a parsed frame':24s} {t_s * 1e3:8.1f} {c_s * 1e3:8.1f}   S = {S:.4f}")
        print(
            f"{'read all cols + S':24s} {t_all * 1e3:8.1f} {c_all * 1e3:8.1f}   "
            "(requirement: parse < 300 ms)"
        )
        print(
            f"{'read needed cols + S':24s} {t_geo * 1e3:8.1f} {c_geo * 1e3:8.1f}   "
            "(what 'drumpost segregation' does)"
        )
        if a.picture:
            from drumpost.geometry import DrumGeometry
            from drumpost.plots import particle_figure
            from drumpost.species import SpeciesSpec

            out = Path(td) / "snap.png"
            t_pic = best(lambda: particle_figure(frame, SpeciesSpec(), DrumGeometry(), "", out), 1)
            print(f"{'snapshot PNG (150 dpi)':24s} {t_pic * 1e3:8.1f} {CPU['last'] * 1e3:8.1f}")
    return 0 if t_parse < 0.3 else 1


if __name__ == "__main__":
    sys.exit(main())
