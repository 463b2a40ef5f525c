"""Fast reader of LAMMPS/LIGGGHTS text dumps (``dump custom`` and ``dump local``).

A text dump is a sequence of frames; each frame is::

    ITEM: TIMESTEP
    <step>
    [ITEM: TIME / ITEM: UNITS / ITEM: LABEL + one line each]   (optional)
    ITEM: NUMBER OF <LABEL>          (LABEL = ATOMS for dump custom, ENTRIES for dump local)
    <n>
    ITEM: BOX BOUNDS <flags>
    <lo> <hi> [tilt]   (3 lines)
    ITEM: <LABEL> <column names...>
    <n lines of numbers>

One file may hold one frame or many; ``.gz`` files (or any file starting with the gzip magic
bytes) are decompressed on the fly. The stream is read in large blocks, a frame body is split
into lines in one call and parsed by one ``numpy.loadtxt`` call (its speed: ``benchmarks/
bench_drumpost.py``, docs/postprocessing.md); only when that fails is the body scanned line by
line to report the exact file line of the problem.

Errors (:class:`~drumpost.errors.DumpFormatError`) name the file and the 1-based line. A last
frame cut short (fewer lines than announced, a header cut off, a last line with fewer values than
columns) gives a :class:`~drumpost.errors.TruncatedFrameWarning` and is skipped; all complete
frames before it are returned.
"""

from __future__ import annotations

import io
import warnings
import zlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import BinaryIO, Callable, Iterator, List, Optional, Sequence

import numpy as np

from .errors import DumpFormatError, PathLike, TruncatedFrameWarning

__all__ = ["TextFrame", "open_dump", "iter_text_frames", "read_text_frames"]


@dataclass
class TextFrame:
    """One frame of a text dump: its header items and the numeric table."""

    path: str
    step: int
    columns: List[str]
    data: np.ndarray  # shape (n, len(columns)), float64
    label: str = "ATOMS"  # ATOMS (dump custom) or ENTRIES (dump local), or a dump_modify label
    time: Optional[float] = None  # from "ITEM: TIME" when the writer provides it
    box: Optional[np.ndarray] = None  # (3, 2) lo/hi, or (3, 3) with tilt factors
    header_line: Optional[int] = 0  # 1-based line of the "ITEM: <LABEL> columns" header
    index_in_file: int = 0
    extra_items: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        return int(self.data.shape[0])

    def column(self, name: str) -> np.ndarray:
        """Column by header name; raises KeyError if absent."""
        return self.data[:, self.columns.index(name)]


class _GzipStream(io.RawIOBase):
    """Decompressing reader that keeps everything before a cut: ``gzip.open`` loses the data of a
    whole read call when the stream ends without its end marker (a run killed while writing).
    Concatenated gzip members (appended dumps) are read one after the other; ``cut`` says why
    the stream ended early, or is None."""

    def __init__(self, raw: BinaryIO, chunk: int = 1 << 20):
        self.raw = raw
        self.chunk = chunk
        self.dec = zlib.decompressobj(wbits=31)
        self.cut: Optional[str] = None
        self.done = False

    def readable(self) -> bool:
        return True

    def read(self, size: int = -1) -> bytes:
        out: List[bytes] = []  # joined once: no quadratic copying of a growing bytes object
        have = 0
        while not self.done and (size < 0 or have < size):
            data = self.raw.read(self.chunk)
            if not data:
                if not self.dec.eof:
                    self.cut = "the gzip stream is cut short"
                self.done = True
                break
            before = len(out)
            try:
                out.append(self.dec.decompress(data))
                while self.dec.eof and self.dec.unused_data:  # next member
                    rest = self.dec.unused_data
                    self.dec = zlib.decompressobj(wbits=31)
                    out.append(self.dec.decompress(rest))
            except zlib.error as exc:
                self.cut = f"the gzip stream is corrupt ({exc})"
                self.done = True
            have += sum(len(b) for b in out[before:])
        return b"".join(out)

    def close(self) -> None:
        self.raw.close()
        super().close()


def open_dump(path: PathLike) -> BinaryIO:
    """Open a dump for binary reading, transparently un-gzipping."""
    p = Path(path)
    try:
        fh = open(p, "rb")  # noqa: SIM115 (returned to the caller)
    except OSError as exc:
        raise DumpFormatError(f"cannot open dump file ({exc.strerror})", p) from exc
    magic = fh.read(2)
    fh.seek(0)
    if magic == b"\x1f\x8b":
        return _GzipStream(fh)  # type: ignore[return-value]
    return fh


class _LineReader:
    """Line access with a 1-based line counter over large blocks of the (decompressed) stream.

    ``take(n)`` splits n lines off the buffer in one C call, which is several times faster than
    iterating a gzip stream line by line.
    """

    def __init__(self, fh: BinaryIO, chunk: int = 1 << 24):
        self.fh = fh
        self.chunk = chunk
        self.buf = b""
        self.pos = 0
        self.eof = False
        self.lineno = 0
        self.last_unterminated = False

    def _fill(self, size: int = 0) -> None:
        data = self.fh.read(max(self.chunk, size))
        if not data:
            self.eof = True
        self.buf = self.buf[self.pos :] + data
        self.pos = 0

    @property
    def cut(self) -> Optional[str]:
        """Why the (gzip) stream ended early, or None."""
        return getattr(self.fh, "cut", None)

    def readline(self) -> bytes:
        idx = self.buf.find(b"\n", self.pos)
        while idx < 0 and not self.eof:
            self._fill()
            idx = self.buf.find(b"\n", self.pos)
        if idx < 0:
            line = self.buf[self.pos :]
            self.pos = len(self.buf)
        else:
            line = self.buf[self.pos : idx + 1]
            self.pos = idx + 1
        if line:
            self.lineno += 1
        return line

    def take(self, n: int) -> List[bytes]:
        """Up to n lines (without their newline); fewer only at the end of the stream."""
        self.last_unterminated = False
        if n == 0:
            return []
        count = self.buf.count(b"\n", self.pos)
        while count < n and not self.eof:
            # read about what the missing lines need at once; count only the new bytes
            have = len(self.buf) - self.pos
            self._fill(int((n - count) * (have / count if count else 0) * 1.05))
            count += self.buf.count(b"\n", have)
        rest = self.buf[self.pos :]
        if count >= n:
            parts = rest.split(b"\n", n)
            tail = parts.pop()
            self.pos = len(self.buf) - len(tail)
        else:
            parts = rest.split(b"\n")
            if parts and parts[-1] == b"":
                parts.pop()
            else:
                self.last_unterminated = bool(parts)
            self.pos = len(self.buf)
            if len(parts) > n:
                parts = parts[:n]
        self.lineno += len(parts)
        return parts


def _truncated(path: PathLike, line: int, what: str) -> None:
    warnings.warn(
        f"{path}:{line}: last frame is truncated ({what}); it is skipped and the complete "
        "frames before it are used",
        TruncatedFrameWarning,
        stacklevel=3,
    )


def _locate_bad_line(
    lines: Sequence[bytes], ncol: int, first_line: int, path: PathLike, header_line: int
) -> DumpFormatError:
    """Scan body lines one by one; return an error for the first bad one."""
    for k, raw in enumerate(lines):
        parts = raw.split()
        lineno = first_line + k
        if len(parts) != ncol:
            shown = raw.decode("utf-8", "replace").strip()[:80]
            return DumpFormatError(
                f"{len(parts)} values where the header (line {header_line}) declares {ncol} "
                f"columns: '{shown}'",
                path,
                lineno,
            )
        for tok in parts:
            try:
                float(tok)
            except ValueError:
                return DumpFormatError(
                    f"cannot read '{tok.decode('utf-8', 'replace')[:40]}' as a number", path, lineno
                )
    return DumpFormatError("body of the frame could not be parsed", path, first_line)


def _parse_body(
    lines: List[bytes],
    ncol: int,
    first_line: int,
    path: PathLike,
    header_line: int,
    usecols: Optional[List[int]] = None,
) -> np.ndarray:
    width = ncol if usecols is None else len(usecols)
    if not lines:
        return np.empty((0, width), dtype=np.float64)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # loadtxt warns on empty input; handled above
            data = np.loadtxt(lines, dtype=np.float64, ndmin=2, comments=None, usecols=usecols)
    except ValueError:
        raise _locate_bad_line(lines, ncol, first_line, path, header_line) from None
    if data.shape != (len(lines), width):
        raise _locate_bad_line(lines, ncol, first_line, path, header_line)
    if usecols is not None and len(lines[-1].split()) != ncol:
        # usecols does not look at the other columns; the last line at least must be complete
        raise _locate_bad_line(lines[-1:], ncol, first_line + len(lines) - 1, path, header_line)
    return data


def _expect_int(raw: bytes, what: str, path: PathLike, line: int) -> int:
    try:
        return int(raw.split()[0])
    except (ValueError, IndexError):
        raise DumpFormatError(
            f"expected an integer ({what}), found '{raw.decode('utf-8', 'replace').strip()[:60]}'",
            path,
            line,
        ) from None


class _Cut(Exception):
    """The file ends inside a frame; ``what`` says where."""

    def __init__(self, what: str):
        super().__init__(what)
        self.what = what


@dataclass
class _Header:
    step: int
    label: str = ""
    n: int = 0
    columns: List[str] = field(default_factory=list)
    header_line: int = 0
    time: Optional[float] = None
    box: Optional[np.ndarray] = None
    extra: dict = field(default_factory=dict)


def _value_line(rd: _LineReader, key: str) -> bytes:
    raw = rd.readline()
    if not raw:
        raise _Cut(f"file ends after ITEM: {key}")
    return raw


def _read_box(rd: _LineReader, path: PathLike) -> np.ndarray:
    rows = []
    for _ in range(3):
        raw = rd.readline()
        if not raw:
            raise _Cut("file ends inside BOX BOUNDS")
        try:
            rows.append([float(v) for v in raw.split()])
        except ValueError:
            raise DumpFormatError(
                "BOX BOUNDS lines must hold 2 or 3 numbers", path, rd.lineno
            ) from None
    if len({len(r) for r in rows}) != 1 or len(rows[0]) not in (2, 3):
        raise DumpFormatError("BOX BOUNDS lines must hold 2 or 3 numbers", path, rd.lineno)
    return np.array(rows)


def _header_item(rd: _LineReader, h: _Header, key: str, path: PathLike) -> None:
    """Read one ``ITEM: key`` of a frame header into ``h``."""
    if key == "TIME":
        raw = _value_line(rd, key)
        try:
            h.time = float(raw.split()[0])
        except (ValueError, IndexError):
            raise DumpFormatError("expected a number after ITEM: TIME", path, rd.lineno) from None
    elif key in ("UNITS", "LABEL"):
        h.extra[key] = _value_line(rd, key).decode("utf-8", "replace").strip()
    elif key.startswith("NUMBER OF"):
        h.label = key[len("NUMBER OF") :].strip()
        raw = _value_line(rd, key)
        h.n = _expect_int(raw, f"number of {h.label.lower()}", path, rd.lineno)
        if h.n < 0:
            raise DumpFormatError(f"negative number of {h.label.lower()}: {h.n}", path, rd.lineno)
    elif key.startswith("BOX BOUNDS"):
        h.box = _read_box(rd, path)
    elif h.label and key.split()[0] == h.label.split()[0]:
        h.columns = key.split()[len(h.label.split()) :]
        h.header_line = rd.lineno
        if not h.columns:
            raise DumpFormatError(f"'ITEM: {h.label}' header lists no columns", path, rd.lineno)
        if len(set(h.columns)) != len(h.columns):
            raise DumpFormatError(
                f"duplicate column names in 'ITEM: {h.label}' header", path, rd.lineno
            )
    elif not h.label and key.startswith(("ATOMS", "ENTRIES")):
        raise DumpFormatError(
            f"'ITEM: {key.split()[0]}' header before 'ITEM: NUMBER OF ...'", path, rd.lineno
        )
    else:
        raise DumpFormatError(f"unknown header item 'ITEM: {key[:40]}'", path, rd.lineno)


def _read_header(rd: _LineReader, path: PathLike) -> Optional[_Header]:
    """The header of the next frame, None at the end of the file (blank lines skipped)."""
    line = rd.readline()
    while line and not line.strip():
        line = rd.readline()  # tolerate blank lines between frames
    if not line:
        return None
    if line.strip() != b"ITEM: TIMESTEP":
        raise DumpFormatError(
            "expected 'ITEM: TIMESTEP' (start of a frame), found "
            f"'{line.decode('utf-8', 'replace').strip()[:60]}'",
            path,
            rd.lineno,
        )
    h = _Header(step=_expect_int(_value_line(rd, "TIMESTEP"), "timestep", path, rd.lineno))
    while not h.columns:
        item = rd.readline()
        if not item:
            raise _Cut("file ends inside the frame header")
        text = item.decode("utf-8", "replace").strip()
        if not text.startswith("ITEM:"):
            raise DumpFormatError(
                f"expected an 'ITEM:' header line, found '{text[:60]}'", path, rd.lineno
            )
        _header_item(rd, h, text[5:].strip(), path)
    return h


def _body_lines(rd: _LineReader, h: _Header) -> List[bytes]:
    lines = rd.take(h.n)
    if len(lines) < h.n:
        raise _Cut(f"{len(lines)} of {h.n} {h.label.lower()} lines present")
    # last line of the file without newline: complete only if it has all values
    if h.n and rd.last_unterminated and len(lines[-1].split()) < len(h.columns):
        raise _Cut("last line cut short")
    return lines


def iter_text_frames(
    path: PathLike,
    want: Optional[Callable[[int], bool]] = None,
    columns: Optional[Sequence[str]] = None,
) -> Iterator[TextFrame]:
    """Yield the frames of one text dump file.

    ``want(step)`` may return False to skip parsing a frame body (the lines are still consumed and
    counted; a skipped frame is not returned). ``columns``: parse only these header names (those
    present; faster); the values of the other columns are then not checked. A frame cut short
    (also a gzip stream cut short) ends the file with a :class:`TruncatedFrameWarning`.
    """
    path = Path(path)
    wanted_cols = None if columns is None else set(columns)
    with open_dump(path) as fh:
        rd = _LineReader(fh)
        index = 0
        while True:
            try:
                h = _read_header(rd, path)
                if h is None:
                    break
                first_line = rd.lineno + 1
                lines = _body_lines(rd, h)
            except _Cut as cut:
                _truncated(path, rd.lineno, cut.what)
                return
            index += 1
            if want is not None and not want(h.step):
                continue
            usecols, names = None, h.columns
            if wanted_cols is not None:
                usecols = [i for i, c in enumerate(h.columns) if c in wanted_cols]
                names = [h.columns[i] for i in usecols]
            data = _parse_body(lines, len(h.columns), first_line, path, h.header_line, usecols)
            yield TextFrame(
                path=str(path),
                step=h.step,
                columns=names,
                data=data,
                label=h.label,
                time=h.time,
                box=h.box,
                header_line=h.header_line,
                index_in_file=index - 1,
                extra_items=h.extra,
            )
        if rd.cut:
            warnings.warn(
                f"{path}:{rd.lineno}: {rd.cut} after the last complete frame; the {index} "
                "complete frames are used",
                TruncatedFrameWarning,
                stacklevel=2,
            )


def read_text_frames(
    paths: Sequence[PathLike] | PathLike, want: Optional[Callable[[int], bool]] = None
) -> List[TextFrame]:
    """All frames of one or more files, in file order."""
    if isinstance(paths, (str, Path)):
        paths = [paths]
    out: List[TextFrame] = []
    for p in paths:
        out.extend(iter_text_frames(p, want=want))
    return out
