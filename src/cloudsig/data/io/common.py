"""What every reader of :mod:`cloudsig.data.io` shares: the unit factors, the extensions, the
:class:`PointCloud` result and the byte and text helpers."""

from __future__ import annotations

import os
import re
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


def _read_bytes(path: str | os.PathLike[str]) -> bytes:
    try:
        data = Path(path).read_bytes()
    except FileNotFoundError:
        raise BadInputError(str(path), "file not found") from None
    except IsADirectoryError:
        raise BadInputError(str(path), "is a directory, not a file") from None
    except OSError as exc:
        raise BadInputError(str(path), f"cannot read: {exc.strerror}") from None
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
