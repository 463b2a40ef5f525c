"""``drumpost info``: frames, steps, counts and columns of dump files."""

from __future__ import annotations

import argparse

from ..runfolder import natural_sorted

NAME = "info"
HELP = "list the frames and columns of dump files"
DESCRIPTION = "Frames, steps, counts and column names of dumps."


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("dumps", nargs="+", metavar="DUMP")


def run(a) -> int:
    from ..dumpio import iter_text_frames
    from ..particles import read_vtu_particles

    for p in natural_sorted(a.dumps):
        if str(p).lower().endswith(".vtu"):
            fr = read_vtu_particles(p)
            print(f"{p}: vtu, step {fr.step}, {fr.n} points, columns {' '.join(fr.columns)}")
            continue
        for tf in iter_text_frames(p):
            print(
                f"{p}: frame {tf.index_in_file}, step {tf.step}, {tf.n} {tf.label.lower()}, "
                f"columns {' '.join(tf.columns)}"
            )
    return 0
