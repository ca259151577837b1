"""LZF decompression (liblzf's format), pure Python: the body of a ``binary_compressed`` PCD.

A stream is a sequence of runs. A control byte below 32 starts a literal run of ``ctrl + 1``
bytes; any other starts a back reference of ``(ctrl >> 5) + 2`` bytes (plus a length byte when
``ctrl >> 5`` is 7) at ``((ctrl & 31) << 8) + next byte + 1`` bytes back. A corrupt stream (a run
past the end, a reference before the start, more output than declared) raises ``ValueError``;
the output never grows past ``expected`` bytes, so a hostile stream cannot exhaust memory.
"""

from __future__ import annotations


def lzf_decompress(data: bytes, expected: int) -> bytes:
    """Decompress ``data``, which must expand to exactly ``expected`` bytes."""
    out = bytearray()
    position, end = 0, len(data)
    while position < end:
        control = data[position]
        position += 1
        if control < 32:
            length = control + 1
            if position + length > end:
                raise ValueError("literal run past the end of the stream")
            out += data[position : position + length]
            position += length
        else:
            length = control >> 5
            if length == 7:
                if position >= end:
                    raise ValueError("back reference cut off")
                length += data[position]
                position += 1
            if position >= end:
                raise ValueError("back reference cut off")
            start = len(out) - ((control & 31) << 8) - data[position] - 1
            position += 1
            length += 2
            if start < 0:
                raise ValueError("back reference before the start of the output")
            if len(out) + length > expected:
                raise ValueError(f"expands past the declared {expected} bytes")
            if start + length <= len(out):
                out += out[start : start + length]
            else:  # an overlapping reference repeats the last bytes
                for k in range(length):
                    out.append(out[start + k])
        if len(out) > expected:
            raise ValueError(f"expands past the declared {expected} bytes")
    if len(out) != expected:
        raise ValueError(f"expands to {len(out)} bytes, not the declared {expected}")
    return bytes(out)
