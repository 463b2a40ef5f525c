"""Exceptions and warnings raised by drumpost.

Every reader error names the file and, where it makes sense, the 1-based line number,
so a user can open the file at the offending place.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional, Union

PathLike = Union[str, Path]


def _where(path: Optional[PathLike], line: Optional[int]) -> str:
    if path is None:
        return ""
    if line is None:
        return f"{path}: "
    return f"{path}:{line}: "


class DrumpostError(Exception):
    """Base class of all drumpost errors (bad input, bad options)."""


class DumpFormatError(DrumpostError, ValueError):
    """A dump file is malformed: garbage, wrong column count, missing header items.

    Attributes ``path`` and ``line`` (1-based, may be None) locate the problem.
    """

    def __init__(self, message: str, path: Optional[PathLike] = None, line: Optional[int] = None):
        self.path = None if path is None else str(path)
        self.line = line
        self.reason = message
        super().__init__(_where(path, line) + message)


class MissingColumnError(DumpFormatError):
    """A dump lacks a column that the requested analysis needs."""


class TruncatedFrameWarning(UserWarning):
    """The last frame of a dump file is incomplete; it is skipped, earlier frames are used."""


class OutputExistsError(DrumpostError, FileExistsError):
    """An output file exists and ``--force`` was not given."""


class OptionError(DrumpostError, ValueError):
    """An option has a value outside its allowed range."""
