"""Entry point of the ``drumpost`` console script; the commands live in :mod:`drumpost._cli`."""

import sys

from ._cli import build_parser, main

__all__ = ["build_parser", "main"]

if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
