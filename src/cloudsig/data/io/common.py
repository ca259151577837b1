"""What every reader of :mod:`cloudsig.data.io` shares: the unit factors, the extensions, the
:class:`PointCloud` result and the byte and text helpers."""

from __future__ import annotations

import math
import os
import re
import stat
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from cloudsig.errors import BadInputError

#: Length of one input unit in metres (Section 3.5: objects "are transformed into the meter scale").
UNIT_FACTORS: dict[str, float] = {"m": 1.0, "cm": 0.01, "mm": 0.001}

#: File extensions :func:`scan_dataset` looks for by default.
DEFAULT_EXTENSIONS: tuple[str, ...] = (".off", ".ply", ".obj", ".stl", ".pcd", ".xyz", ".npy")


@dataclass(frozen=True)
class PointCloud:
    """An unstructured point cloud (Section 3.5): ``points`` (n, 3) float64 in metres."""

    points: NDArray[np.float64]

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", np.asarray(self.points, dtype=np.float64).reshape(-1, 3))


#: The longest one input file may take to read (seconds): a read that makes less progress is
#: stopped with an error naming the file, so a slow or stalled source cannot hold a job forever.
DEFAULT_READ_SECONDS = 300.0

#: Bytes read per step of :func:`read_input_bytes` (the deadline is checked between steps).
_READ_BLOCK = 1 << 22

_FILE_KINDS = (
    (stat.S_ISFIFO, "a named pipe (FIFO)"),
    (stat.S_ISSOCK, "a socket"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISDIR, "a directory"),
)


def not_regular_reason(mode: int) -> str | None:
    """Why a file of this ``st_mode`` is refused as input (``None`` for a regular file).

    Only regular files are read: a FIFO or a socket would make the reader wait for a writer
    forever, a device (``/dev/zero``) never ends.
    """
    if stat.S_ISREG(mode):
        return None
    kind = next((name for test, name in _FILE_KINDS if test(mode)), "not a file")
    return f"not a regular file: {kind}"


def check_regular_file(path: str | os.PathLike[str]) -> os.stat_result:
    """The ``stat`` of an input file (symlinks followed), or :class:`BadInputError` naming it:
    missing, unreadable, or not a regular file (:func:`not_regular_reason`). Never opens it."""
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise BadInputError(str(path), "file not found") from None
    except OSError as exc:
        raise BadInputError(str(path), f"cannot read: {exc.strerror}") from None
    reason = not_regular_reason(info.st_mode)
    if reason is not None:
        raise BadInputError(str(path), reason)
    return info


@contextmanager
def open_input(path: str | os.PathLike[str]) -> Iterator[tuple[int, os.stat_result]]:
    """An input file's descriptor and ``stat``, closed on exit.

    The file is opened without blocking (a FIFO cannot hold the open) and checked on its open
    descriptor to be a regular file, so a FIFO, socket or device, or a symlink to one, is
    refused at once with "not a regular file"; an ``OSError`` while it is open becomes a
    :class:`BadInputError` naming the file.
    """
    source = str(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise BadInputError(source, "file not found") from None
    except IsADirectoryError:
        raise BadInputError(source, "is a directory, not a file") from None
    except OSError as exc:
        raise BadInputError(source, f"cannot read: {exc.strerror}") from None
    try:
        info = os.fstat(fd)
        reason = not_regular_reason(info.st_mode)
        if reason is not None:
            raise BadInputError(source, reason)
        yield fd, info
    except OSError as exc:
        raise BadInputError(source, f"cannot read: {exc.strerror}") from None
    finally:
        os.close(fd)


def file_too_large(source: str, size: int, max_bytes: int) -> BadInputError:
    """The error for an input above the size limit (``dataset.max_file_mb``)."""
    return BadInputError(source, f"file too large: {_size(size)}, above the limit of {_size(max_bytes)} "
                                 "(dataset.max_file_mb)")


def read_input_bytes(
    path: str | os.PathLike[str], max_bytes: int | None = None, max_seconds: float = DEFAULT_READ_SECONDS
) -> bytes:
    """The bytes of one input file, bounded in size and in time.

    Opened by :func:`open_input` (never waits on a FIFO, refuses what is not a regular file). At
    most ``max_bytes`` are read (a larger file is refused); a read slower than ``max_seconds``
    in all is stopped.

    Raises
    ------
    BadInputError
        Naming the file: missing, a directory, unreadable, not a regular file, larger than
        ``max_bytes``, or too slow to read.
    """
    with open_input(path) as (fd, info):
        if max_bytes is not None and info.st_size > max_bytes:
            raise file_too_large(str(path), info.st_size, max_bytes)
        return _read_until(fd, str(path), max_bytes, max_seconds)


def _read_until(fd: int, source: str, max_bytes: int | None, max_seconds: float) -> bytes:
    """Read ``fd`` to its end in blocks, within ``max_bytes`` and ``max_seconds``."""
    deadline = time.monotonic() + float(max_seconds)
    limit = math.inf if max_bytes is None else max_bytes
    blocks, total = [], 0
    while True:
        block = os.read(fd, _READ_BLOCK)
        if not block:
            break
        blocks.append(block)
        total += len(block)
        if total > limit:  # the file grew while it was read
            raise BadInputError(source, f"file too large: above the limit of {_size(int(limit))} (dataset.max_file_mb)")
        if time.monotonic() > deadline:
            raise BadInputError(source, f"reading took longer than {max_seconds:g} s; stopped after {_size(total)}")
    return b"".join(blocks)


def _size(n_bytes: int) -> str:
    return f"{n_bytes} bytes" if n_bytes < 2**20 else f"{n_bytes / 2**20:.1f} MB"


def _read_bytes(path: str | os.PathLike[str]) -> bytes:
    """The bytes of a reader's input file (:func:`read_input_bytes`); an empty file is refused."""
    data = read_input_bytes(path)
    if not data:
        raise BadInputError(str(path), "empty file")
    return data


def _text_lines(data: bytes, source: str, fmt: str) -> list[str]:
    """Decode a text format, strip ``#`` comments and blank lines."""
    if b"\x00" in data:
        raise BadInputError(source, f"cannot parse as {fmt}: binary data in a text format")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise BadInputError(source, f"cannot parse as {fmt}: not UTF-8 text") from None
    text = re.sub(r"#[^\n]*", "", text).strip()
    # One regex split (C speed) strips every line and drops blank ones.
    return re.split(r"\s*\n\s*", text) if text else []
