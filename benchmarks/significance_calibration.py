#!/usr/bin/env python3
"""Calibration of drumpost's significance rule on synthetic series with known answers.

Time averages: stationary AR(1) series of n frames with lag-one correlation rho; the exact
variance of their mean is sigma^2/n [1 + 2 sum_{t<n} (1 - t/n) rho^t], which tends to
sigma^2/n (1+rho)/(1-rho).
For each (n, rho): the RMS of drumpost's SE against that value, the coverage of its 95 %
interval, the mean degrees of freedom and the share of estimates that carry a warning.
Ensembles: coverage of the 95 % interval of a k-member mean and of the Welch difference of two
ensembles with unequal spreads. Fixed RNG seed: the table is reproducible to the digit.

    .venv/bin/python benchmarks/significance_calibration.py [--draws 1000] [--seed 2011]
"""

from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np

from drumpost.significance import compare, ensemble_mean, time_average

CASES = ((1000, 0.0), (1000, 0.8), (200, 0.8), (60, 0.0), (60, 0.5), (60, 0.8))


def ar1(rng: np.random.Generator, n: int, rho: float, draws: int) -> np.ndarray:
    e = rng.standard_normal((draws, n)) * math.sqrt(1 - rho**2)
    y = np.empty_like(e)
    y[:, 0] = rng.standard_normal(draws)
    for i in range(1, n):
        y[:, i] = rho * y[:, i - 1] + e[:, i]
    return y


def exact_se(n: int, rho: float) -> float:
    t = np.arange(1, n)
    return math.sqrt((1 + 2 * float(np.sum((1 - t / n) * rho**t))) / n)


def time_average_rows(rng: np.random.Generator, draws: int):
    for n, rho in CASES:
        est = [time_average(y) for y in ar1(rng, n, rho, draws)]
        se = math.sqrt(float(np.mean([e.se**2 for e in est])))
        cover = np.mean([lo <= 0 <= hi for lo, hi in (e.interval() for e in est)])
        dof = float(np.mean([e.dof for e in est]))
        warned = float(np.mean([e.warning is not None for e in est]))
        true = exact_se(n, rho)
        yield (f"| {n} | {rho:g} | {true:.4f} | {se:.4f} | {se / true:.3f} | {cover:.3f} | "
               f"{dof:.1f} | {warned:.1%} |")  # fmt: skip


def ensemble_rows(rng: np.random.Generator, draws: int):
    for k in (2, 3, 5, 10):
        V = rng.standard_normal((draws, k))
        cover = np.mean([lo <= 0 <= hi for lo, hi in (ensemble_mean(v).interval() for v in V)])
        yield f"| mean of {k} members | {cover:.3f} |"
    A = 0.5 * rng.standard_normal((draws, 3))
    B = 2.0 * rng.standard_normal((draws, 6))
    cover = np.mean(
        [
            (c.low <= 0 <= c.high)
            for c in (compare(ensemble_mean(a), ensemble_mean(b)) for a, b in zip(A, B))
        ]
    )
    yield f"| Welch difference, 3 members (sd 0.5) vs 6 (sd 2) | {cover:.3f} |"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--draws", type=int, default=1000, help="synthetic series per case (1000)")
    p.add_argument("--seed", type=int, default=2011, help="RNG seed (2011)")
    a = p.parse_args(argv)
    if a.draws < 10:
        p.error(f"--draws must be >= 10, got {a.draws}")
    rng = np.random.default_rng(a.seed)
    t0 = time.perf_counter()
    print(f"draws per case: {a.draws}, RNG seed {a.seed}; binomial s.d. of a 95 % coverage: "
          f"{math.sqrt(0.95 * 0.05 / a.draws):.3f}", flush=True)  # fmt: skip
    print("\n| n | rho | exact SE | RMS of SE | ratio | 95 % coverage | mean dof | warned |")
    print("|---|---|---|---|---|---|---|---|")
    for row in time_average_rows(rng, a.draws):
        print(row, flush=True)
    print("\n| ensemble interval | 95 % coverage |\n|---|---|")
    for row in ensemble_rows(rng, a.draws):
        print(row, flush=True)
    print(f"\n{time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
