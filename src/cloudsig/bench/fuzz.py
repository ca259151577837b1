"""A fuzz harness for the geometry readers: mutated copies of valid files of every format.

Every case is one mutated file handed to :func:`cloudsig.data.io.load_geometry` in a worker
process, and ends in one of :data:`OUTCOMES`:

- ``loaded``: the file gave a valid mesh or cloud;
- ``clean error``: a :class:`~cloudsig.errors.BadInputError` whose message names the file;
- ``uncaught exception``: any other exception (or a BadInputError that does not name the file);
- ``crash``: the worker died (a signal, or an exit without an answer);
- ``hang``: no answer within the time limit (the worker is killed).

Workers run under an address-space limit, so a reader that tries to allocate without bound shows
up as an uncaught ``MemoryError`` instead of taking the machine down. The target is 0 uncaught
exceptions, 0 crashes and 0 hangs.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import re
import struct
import tempfile
import time
from collections import Counter
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["MUTATIONS", "OUTCOMES", "mutate", "run_fuzz", "seed_files"]

OUTCOMES: tuple[str, ...] = ("loaded", "clean error", "uncaught exception", "crash", "hang")


# ------------------------------------------------------------------ valid seed files

def _tetra() -> tuple[np.ndarray, np.ndarray]:
    vertices = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], dtype=np.float64)
    faces = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3], [1, 4, 2]])
    return vertices, faces


def _sphere(n: int = 24) -> Any:
    """A UV sphere of ``2 n (n - 1)`` triangles: a seed large enough for truncations to land
    anywhere in its vertex and face tables."""
    from cloudsig.data.mesh import Mesh

    theta, phi = np.meshgrid(np.linspace(0.1, np.pi - 0.1, n), np.linspace(0, 2 * np.pi, n, endpoint=False))
    vertices = np.column_stack([np.sin(theta).ravel() * np.cos(phi).ravel(),
                                np.sin(theta).ravel() * np.sin(phi).ravel(), np.cos(theta).ravel()])
    index = np.arange(n * n).reshape(n, n)
    a, b = index, np.roll(index, -1, axis=0)
    quads = np.stack([a[:, :-1], b[:, :-1], b[:, 1:], a[:, 1:]], axis=-1).reshape(-1, 4)
    faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    return Mesh(vertices, faces)


def _cloud(n: int = 64) -> np.ndarray:
    return np.random.default_rng(7).normal(size=(n, 3))


def _lzf_literals(data: bytes) -> bytes:
    """A valid LZF stream of literal runs only (what a compressor without matches emits)."""
    out = bytearray()
    for start in range(0, len(data), 32):
        chunk = data[start : start + 32]
        out.append(len(chunk) - 1)
        out += chunk
    return bytes(out)


def _pcd_header(n: int, mode: str) -> bytes:
    return (
        "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
        f"WIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {mode}\n"
    ).encode("ascii")


def seed_files(folder: str | os.PathLike[str]) -> list[Path]:
    """Write one valid file of every supported format and variant into ``folder``."""
    from cloudsig.data.io import write_ply_mesh, write_ply_points
    from cloudsig.data.mesh import Mesh

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    vertices, faces = _tetra()
    cloud = _cloud()
    files: dict[str, bytes] = {}
    v_text = "".join(f"{x} {y} {z}\n" for x, y, z in vertices)
    files["mesh.off"] = (f"OFF\n{len(vertices)} {len(faces) + 1} 0\n{v_text}"
                         + "".join(f"3 {a} {b} {c}\n" for a, b, c in faces) + "4 0 1 4 2\n").encode()
    files["mesh.obj"] = ("# cloudsig fuzz seed\no tetra\n" + "".join(f"v {x} {y} {z}\n" for x, y, z in vertices)
                         + "vn 0 0 1\ng faces\n" + "".join(f"f {a + 1}//1 {b + 1}//1 {c + 1}//1\n" for a, b, c in faces)
                         + "f -1 -2 -3 -4\n").encode()
    files["points.obj"] = "".join(f"v {x} {y} {z}\n" for x, y, z in cloud).encode()
    facets = vertices[faces]
    files["mesh_binary.stl"] = (b"cloudsig fuzz seed".ljust(80, b" ") + struct.pack("<I", len(faces))
                                + b"".join(struct.pack("<12fH", 0, 0, 0, *f.ravel(), 0) for f in facets))
    files["mesh_ascii.stl"] = ("solid seed\n" + "".join(
        "facet normal 0 0 0\nouter loop\n" + "".join(f"vertex {x} {y} {z}\n" for x, y, z in f)
        + "endloop\nendfacet\n" for f in facets) + "endsolid seed\n").encode()
    files["mesh_ascii.ply"] = ("ply\nformat ascii 1.0\ncomment seed\nelement vertex 5\nproperty float x\n"
                               "property float y\nproperty float z\nelement face 6\n"
                               "property list uchar int vertex_indices\nend_header\n" + v_text
                               + "".join(f"3 {a} {b} {c}\n" for a, b, c in faces) + "4 0 1 4 2\n").encode()
    files["mesh_polygons.ply"] = (b"ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty double x\n"
                                  b"property double y\nproperty double z\nproperty uchar red\nelement face 6\n"
                                  b"property list uchar int vertex_indices\nproperty float quality\nend_header\n")
    files["mesh_polygons.ply"] += b"".join(struct.pack("<3dB", *v, 200) for v in vertices)
    polygons = [struct.pack("<B3i", 3, *f) for f in faces] + [struct.pack("<B4i", 4, 0, 1, 4, 2)]
    files["mesh_polygons.ply"] += b"".join(row + struct.pack("<f", 0.5) for row in polygons)  # quality
    files["pcd_ascii.pcd"] = _pcd_header(len(cloud), "ascii") + "".join(
        f"{x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in cloud).encode()
    files["pcd_binary.pcd"] = _pcd_header(len(cloud), "binary") + cloud.astype("<f4").tobytes()
    columns = np.ascontiguousarray(cloud.astype("<f4").T).tobytes()
    compressed = _lzf_literals(columns)
    files["pcd_compressed.pcd"] = (_pcd_header(len(cloud), "binary_compressed")
                                   + struct.pack("<II", len(compressed), len(columns)) + compressed)
    files["points.xyz"] = "".join(f"{x} {y} {z}\n" for x, y, z in cloud).encode()
    paths = [folder / name for name in files]
    for path, data in zip(paths, files.values()):
        path.write_bytes(data)
    write_ply_mesh(folder / "mesh_binary.ply", Mesh(vertices, faces))
    write_ply_mesh(folder / "mesh_large.ply", _sphere())
    write_ply_points(folder / "points_binary.ply", cloud)
    np.save(folder / "points.npy", cloud)
    return sorted(paths + [folder / name for name in ("mesh_binary.ply", "mesh_large.ply", "points_binary.ply",
                                                       "points.npy")])


# ------------------------------------------------------------------ mutations

_NUMBER = re.compile(rb"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def _truncate(data: bytes, rng: np.random.Generator) -> bytes:
    return data[: int(rng.integers(0, len(data)))]


def _flip_bytes(data: bytes, rng: np.random.Generator) -> bytes:
    out = bytearray(data)
    for i in rng.integers(0, len(out), size=int(rng.integers(1, 9))):
        out[i] ^= int(rng.integers(1, 256))
    return bytes(out)


def _insert_garbage(data: bytes, rng: np.random.Generator) -> bytes:
    at = int(rng.integers(0, len(data) + 1))
    return data[:at] + rng.bytes(int(rng.integers(1, 64))) + data[at:]


def _replace_number(data: bytes, rng: np.random.Generator, tokens: Sequence[bytes]) -> bytes:
    matches = list(_NUMBER.finditer(data[:4096]))
    if not matches:
        return _flip_bytes(data, rng)
    m = matches[int(rng.integers(0, len(matches)))]
    return data[: m.start()] + tokens[int(rng.integers(0, len(tokens)))] + data[m.end() :]


def _change_count(data: bytes, rng: np.random.Generator) -> bytes:
    return _replace_number(data, rng, (b"0", b"-1", b"1", b"2", b"7", b"1000", b"65536"))


def _huge_count(data: bytes, rng: np.random.Generator) -> bytes:
    return _replace_number(data, rng, (b"1000000000", b"2147483647", b"4294967295",
                                       b"18446744073709551616", b"99999999999999999999"))


def _nan_inf(data: bytes, rng: np.random.Generator) -> bytes:
    return _replace_number(data, rng, (b"nan", b"inf", b"-inf", b"NaN", b"1e308", b"-1e308", b"1e999"))


def _line_endings(data: bytes, rng: np.random.Generator) -> bytes:
    return data.replace(b"\n", (b"\r\n", b"\r", b"\n\n", b" \n")[int(rng.integers(0, 4))])


def _repeat_header(data: bytes, rng: np.random.Generator) -> bytes:
    end = data.find(b"end_header")
    cut = end + len(b"end_header\n") if end >= 0 else min(len(data), int(rng.integers(1, 200)))
    return data[:cut] + data[:cut] + data[cut:]


def _swap_lines(data: bytes, rng: np.random.Generator) -> bytes:
    lines = data.split(b"\n")
    if len(lines) < 3:
        return _insert_garbage(data, rng)
    i, j = rng.integers(0, len(lines), size=2)
    lines[i], lines[j] = lines[j], lines[i]
    return b"\n".join(lines)


#: Mutation name -> function of (data, rng); a case applies one to three of them.
MUTATIONS: dict[str, Callable[[bytes, np.random.Generator], bytes]] = {
    "truncate": _truncate,
    "flip bytes": _flip_bytes,
    "insert garbage": _insert_garbage,
    "change a count": _change_count,
    "huge count": _huge_count,
    "nan/inf token": _nan_inf,
    "line endings": _line_endings,
    "repeat header": _repeat_header,
    "swap lines": _swap_lines,
}


def mutate(data: bytes, rng: np.random.Generator) -> tuple[bytes, list[str]]:
    """``data`` after one to three random mutations, and their names."""
    names = [str(n) for n in rng.choice(list(MUTATIONS), size=int(rng.integers(1, 4)))]
    for name in names:
        if data:
            data = MUTATIONS[name](data, rng)
    return data, names


# ------------------------------------------------------------------ workers

def _worker(connection: Any, memory_bytes: int) -> None:
    """Load each path the parent sends; answer ``(outcome, message)``."""
    import resource
    import traceback
    import warnings

    resource.setrlimit(resource.RLIMIT_AS, (memory_bytes, memory_bytes))
    warnings.simplefilter("ignore")  # numpy's overflow warnings on garbage: the outcome is what counts
    from cloudsig.data.io import load_geometry
    from cloudsig.errors import BadInputError

    while True:
        path = connection.recv()
        if path is None:
            return
        try:
            load_geometry(path)
            answer = ("loaded", "")
        except BadInputError as error:
            named = str(path) in str(error)
            answer = ("clean error" if named else "uncaught exception", str(error)[:300])
        except BaseException as error:  # noqa: BLE001 - classifying every escape is the point
            answer = ("uncaught exception", "".join(traceback.format_exception_only(error)).strip()[:300])
        connection.send(answer)


class _Pool:
    """Worker processes, each restarted after a crash or a hang."""

    def __init__(self, workers: int, memory_bytes: int, target: Callable[[Any, int], None] | None = None) -> None:
        self.context = mp.get_context("fork")  # no re-import of the caller's main module
        self.memory_bytes = memory_bytes
        self.target = _worker if target is None else target
        self.slots = [self._start() for _ in range(workers)]

    def _start(self) -> tuple[Any, Any]:
        parent, child = self.context.Pipe()
        process = self.context.Process(target=self.target, args=(child, self.memory_bytes), daemon=True)
        process.start()
        child.close()
        return process, parent

    def run(self, slot: int, path: str, timeout: float) -> tuple[str, str]:
        process, connection = self.slots[slot]
        try:
            connection.send(path)
        except OSError:  # died after its last answer
            process.join(5)
            self.slots[slot] = self._start()
            process, connection = self.slots[slot]
            connection.send(path)
        if connection.poll(timeout):
            try:
                return connection.recv()
            except (EOFError, OSError):
                pass
        else:
            process.kill()
            process.join()
            self.slots[slot] = self._start()
            return "hang", f"no answer within {timeout:g} s"
        process.join(5)
        self.slots[slot] = self._start()
        code = process.exitcode
        how = f"signal {-code}" if code is not None and code < 0 else f"exit code {code}"
        return "crash", f"worker died ({how})"

    def close(self) -> None:
        for process, connection in self.slots:
            try:
                connection.send(None)
            except (BrokenPipeError, OSError):
                pass
            process.join(5)
            if process.is_alive():
                process.kill()


def run_fuzz(
    cases: int = 10_000,
    seed: int = 0,
    workers: int = 2,
    timeout_s: float = 20.0,
    memory_mb: int = 2048,
    folder: str | os.PathLike[str] | None = None,
) -> dict[str, Any]:
    """Run ``cases`` mutated files through the readers; counts by outcome and by format, the
    non-clean cases (outcome, format, mutations, message) and the run's time.

    Cases are spread over the formats in turn; ``seed`` fixes every mutation. The workers
    answer one case at a time each, in parallel.
    """
    from concurrent.futures import ThreadPoolExecutor

    rng = np.random.default_rng(seed)
    work = Path(tempfile.mkdtemp(prefix="cloudsig-fuzz-") if folder is None else folder)
    seeds = seed_files(work / "seeds")
    plan = []
    for case in range(cases):
        source = seeds[case % len(seeds)]
        data, names = mutate(source.read_bytes(), rng)
        path = work / f"case{case:06d}{source.suffix}"
        path.write_bytes(data)
        plan.append((str(path), source.name, names))
    pool = _Pool(workers, memory_mb * 2**20)
    start = time.perf_counter()
    outcomes: list[tuple[str, str]] = [("", "")] * cases

    def lane(slot: int) -> None:
        for case in range(slot, cases, workers):
            outcomes[case] = pool.run(slot, plan[case][0], timeout_s)
            os.unlink(plan[case][0])

    try:
        with ThreadPoolExecutor(workers) as executor:
            list(executor.map(lane, range(workers)))
    finally:
        pool.close()
    counts = Counter(outcome for outcome, _ in outcomes)
    by_format: dict[str, Counter] = {}
    for (_, source, _), (outcome, _) in zip(plan, outcomes):
        by_format.setdefault(source, Counter())[outcome] += 1
    bad = [
        {"case": i, "outcome": o, "seed_file": plan[i][1], "mutations": plan[i][2], "message": m}
        for i, (o, m) in enumerate(outcomes) if o not in ("loaded", "clean error")
    ]
    return {
        "cases": cases,
        "seed": seed,
        "counts": {name: counts.get(name, 0) for name in OUTCOMES},
        "by_seed_file": {k: {name: v.get(name, 0) for name in OUTCOMES} for k, v in sorted(by_format.items())},
        "not_clean": bad,
        "seconds": round(time.perf_counter() - start, 1),
        "timeout_s": timeout_s,
        "memory_mb": memory_mb,
    }
