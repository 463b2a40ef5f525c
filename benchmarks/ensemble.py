#!/usr/bin/env python3
"""Moved: the ensemble studies' command is `studies` (installed into .venv by `make venv`), with
the subcommands this script had (run, status, report, findings, trend, compare, freeze) and the
same arguments. This stub prints the command to use instead, in one line, and exits 2."""

from __future__ import annotations

import shlex
import sys


def main(argv: list[str]) -> int:
    new = shlex.join(["studies", *argv]) if argv else "studies --help"
    sys.stderr.write(f"benchmarks/ensemble.py moved: use `{new}` (.venv/bin/studies)\n")
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
