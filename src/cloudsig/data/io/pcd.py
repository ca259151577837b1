"""PCD v0.7 clouds (ascii and binary) with numpy only; ``binary_compressed`` goes to open3d."""

from __future__ import annotations

import os

import numpy as np
from numpy.typing import NDArray

from cloudsig.data.io.common import _read_bytes, _text_lines, _Unsupported
from cloudsig.errors import BadInputError

#: PCD (TYPE, SIZE) -> numpy dtype code; F is float, I signed and U unsigned integer.
_PCD_TYPES = {
    **{("F", size): f"f{size}" for size in (4, 8)},
    **{(kind, size): f"{kind.lower()}{size}" for kind in "IU" for size in (1, 2, 4, 8)},
}


def _read_pcd(path: str | os.PathLike[str]) -> NDArray[np.float64]:
    """Read x, y, z of an uncompressed (ascii or binary) PCD v0.7 file with numpy only.

    Rows with NaN coordinates are dropped: in PCD a NaN marks "no measurement" (PCL's
    ``is_dense = false`` convention, also what open3d does). ``binary_compressed`` raises
    :class:`_Unsupported` (open3d reads it).
    """
    source = str(path)
    data = _read_bytes(path)
    header: dict[str, list[str]] = {}
    pos = 0
    while pos < len(data) and len(header) < 64:
        end = data.find(b"\n", pos)
        end = len(data) if end < 0 else end
        try:
            line = data[pos:end].decode("ascii").strip()
        except UnicodeDecodeError:
            raise BadInputError(source, "cannot parse as PCD: header is not ASCII text") from None
        pos = end + 1
        if not line or line.startswith("#"):
            continue
        words = line.split()
        header[words[0].upper()] = words[1:]
        if words[0].upper() == "DATA":
            break
    if "DATA" not in header or "FIELDS" not in header:
        raise BadInputError(source, "cannot parse as PCD: missing FIELDS or DATA header line")
    fields = header["FIELDS"]
    try:
        sizes = [int(s) for s in header.get("SIZE", ["4"] * len(fields))]
        types = header.get("TYPE", ["F"] * len(fields))
        counts = [int(c) for c in header.get("COUNT", ["1"] * len(fields))]
        n_points = (
            int(header["POINTS"][0])
            if "POINTS" in header
            else int(header["WIDTH"][0]) * int(header.get("HEIGHT", ["1"])[0])
        )
        mode = header["DATA"][0].lower()
        if not (len(sizes) == len(types) == len(counts) == len(fields)):
            raise ValueError
    except (ValueError, KeyError, IndexError):
        raise BadInputError(source, "cannot parse as PCD: inconsistent header") from None
    if not {"x", "y", "z"} <= set(fields):
        raise BadInputError(source, "cannot parse as PCD: fields lack x, y, z")
    if mode == "binary":
        try:
            dtype = np.dtype(
                [
                    (f if f != "_" else f"_pad{i}", "<" + _PCD_TYPES[(t.upper(), s)], (c,))
                    for i, (f, s, t, c) in enumerate(zip(fields, sizes, types, counts))
                ]
            )
        except KeyError:
            raise BadInputError(source, "cannot parse as PCD: unknown SIZE/TYPE") from None
        available = (len(data) - pos) // dtype.itemsize
        if available < n_points:
            raise BadInputError(
                source, f"truncated: header declares {n_points} points, file holds {available}"
            )
        table = np.frombuffer(data, dtype=dtype, count=n_points, offset=pos)
        points = np.column_stack([table[a][:, 0] for a in "xyz"]).astype(np.float64)
    elif mode == "ascii":
        columns = np.cumsum([0] + counts[:-1])
        usecols = [int(columns[fields.index(a)]) for a in "xyz"]
        lines = _text_lines(data[pos:], source, "PCD")
        if len(lines) < n_points:
            raise BadInputError(
                source, f"truncated: header declares {n_points} points, file holds {len(lines)}"
            )
        try:
            table = np.array(" ".join(lines[:n_points]).split(), dtype=np.float64)
            points = table.reshape(n_points, -1)[:, usecols]
        except ValueError:
            raise BadInputError(source, "cannot parse as PCD: bad ascii data") from None
    else:
        raise _Unsupported(f"PCD DATA {mode}")
    return points[~np.isnan(points).any(axis=1)]
