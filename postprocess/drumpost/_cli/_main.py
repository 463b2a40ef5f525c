"""``drumpost COMMAND``: one module per command (``add_args`` + ``run``), registered here."""

from __future__ import annotations

import argparse
import shlex
import sys
import warnings
from typing import Optional, Sequence

from .. import __version__
from ..errors import DrumpostError
from . import (
    animate,
    forces,
    info,
    liquid,
    pattern,
    report,
    segregation,
    snapshot,
    stages,
    validate,
    vtk,
)

DESCRIPTION = """Post-processing of LIGGGHTS rotating-drum runs (Gao et al. 2011 reproduction):
segregation index S(t), mixing stages, petal/moon pattern, force networks, pictures, animation,
validation, reports and ParaView files. Lengths in m on input, mm in figures. See
docs/postprocessing.md."""

#: the commands, in the order ``drumpost --help`` lists them
COMMANDS = (
    segregation,
    stages,
    snapshot,
    animate,
    forces,
    pattern,
    liquid,
    validate,
    report,
    vtk,
    info,
)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="drumpost", description=DESCRIPTION)
    ap.add_argument("--version", action="version", version=f"drumpost {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for cmd in COMMANDS:
        p = sub.add_parser(cmd.NAME, help=cmd.HELP, description=cmd.DESCRIPTION)
        cmd.add_args(p)
        p.set_defaults(func=cmd.run)
    return ap


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    args.command_line = "drumpost " + shlex.join(sys.argv[1:] if argv is None else list(argv))

    def show(message, category, filename, lineno, file=None, line=None) -> None:
        print(f"drumpost {args.command}: warning: {message}", file=sys.stderr)

    with warnings.catch_warnings():
        warnings.showwarning = show
        try:
            return int(args.func(args) or 0)
        except DrumpostError as exc:
            print(f"drumpost {args.command}: error: {exc}", file=sys.stderr)
            return 2
        except BrokenPipeError:  # output piped into head & co.
            sys.stderr.close()
            return 0
        except OSError as exc:  # a folder that cannot be written, a file that cannot be read
            where = f"{exc.filename}: " if exc.filename else ""
            print(f"drumpost {args.command}: error: {where}{exc.strerror or exc}", file=sys.stderr)
            return 2
