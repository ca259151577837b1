"""PCD v0.7 clouds (ascii, binary and binary_compressed) with numpy only."""

from __future__ import annotations

import os

import numpy as np
from numpy.typing import NDArray

from cloudsig.data.io.common import _read_bytes, _text_lines
from cloudsig.data.io.lzf import lzf_decompress
from cloudsig.errors import BadInputError

#: PCD (TYPE, SIZE) -> numpy dtype code; F is float, I signed and U unsigned integer.
_PCD_TYPES = {
    **{("F", size): f"f{size}" for size in (4, 8)},
    **{(kind, size): f"{kind.lower()}{size}" for kind in "IU" for size in (1, 2, 4, 8)},
}


def _read_pcd(path: str | os.PathLike[str]) -> NDArray[np.float64]:
    """Read x, y, z of a PCD v0.7 file (ascii, binary or binary_compressed) with numpy only.

    Rows with NaN coordinates are dropped: in PCD a NaN marks "no measurement" (PCL's
    ``is_dense = false`` convention, also what open3d does).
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
        if n_points < 0 or min(counts + sizes, default=1) < 1 or max(counts, default=1) > 4096:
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
        except (ValueError, IndexError):
            raise BadInputError(source, "cannot parse as PCD: bad ascii data") from None
    elif mode == "binary_compressed":
        points = _compressed_points(data, pos, n_points, fields, sizes, types, counts, source)
    else:
        raise BadInputError(source, f"cannot parse as PCD: unknown DATA mode {mode!r}")
    return points[~np.isnan(points).any(axis=1)]


def _compressed_points(
    data: bytes, pos: int, n_points: int, fields: list[str], sizes: list[int], types: list[str],
    counts: list[int], source: str,
) -> NDArray[np.float64]:
    """x, y, z of a ``binary_compressed`` body: two little-endian uint32 sizes (compressed,
    uncompressed), then LZF data that expands to each field's values for all points in turn."""
    if len(data) < pos + 8:
        raise BadInputError(source, "truncated: binary_compressed PCD without its size words")
    compressed, uncompressed = (int(v) for v in np.frombuffer(data, "<u4", count=2, offset=pos))
    try:
        widths = [np.dtype("<" + _PCD_TYPES[(t.upper(), s)]).itemsize * c for s, t, c in zip(sizes, types, counts)]
    except KeyError:
        raise BadInputError(source, "cannot parse as PCD: unknown SIZE/TYPE") from None
    if uncompressed != n_points * sum(widths):
        raise BadInputError(
            source, f"cannot parse as PCD: {uncompressed} uncompressed bytes for {n_points} points "
            f"of {sum(widths)} bytes"
        )
    body = data[pos + 8 : pos + 8 + compressed]
    if len(body) < compressed:
        raise BadInputError(source, f"truncated: header declares {compressed} compressed bytes, file holds {len(body)}")
    try:
        raw = lzf_decompress(body, uncompressed)
    except ValueError as exc:
        raise BadInputError(source, f"cannot parse as PCD: corrupt compressed data ({exc})") from None
    offsets = np.concatenate([[0], np.cumsum(widths)]) * n_points
    columns = []
    for axis in "xyz":
        i = fields.index(axis)
        dtype = np.dtype("<" + _PCD_TYPES[(types[i].upper(), sizes[i])])
        block = np.frombuffer(raw, dtype, count=n_points * counts[i], offset=int(offsets[i]))
        columns.append(block.reshape(n_points, counts[i])[:, 0])
    return np.column_stack(columns).astype(np.float64)
