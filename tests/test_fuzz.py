"""The readers under mutated input (cloudsig.bench.fuzz): no uncaught exception, crash or hang,
and every error names the file. ``make fuzz`` runs 10 000 cases; this quick run a few thousand."""

from __future__ import annotations

import numpy as np

from cloudsig.bench.fuzz import MUTATIONS, OUTCOMES, _Pool, mutate, run_fuzz, seed_files
from cloudsig.data.io import load_geometry
from cloudsig.data.io.lzf import lzf_decompress


def test_every_seed_file_loads(tmp_path):
    seeds = seed_files(tmp_path)
    assert {p.suffix for p in seeds} == {".off", ".ply", ".obj", ".stl", ".pcd", ".xyz", ".npy"}
    for path in seeds:
        load_geometry(path)


def test_mutations_change_the_bytes_and_are_seeded():
    data = b"ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2 3\n4 5 6\n7 8 9\n"
    first = [mutate(data, np.random.default_rng(s)) for s in range(50)]
    again = [mutate(data, np.random.default_rng(s)) for s in range(50)]
    assert first == again and sum(out != data for out, _ in first) >= 45
    assert {name for _, names in first for name in names} <= set(MUTATIONS)


def test_a_quick_fuzz_run_has_no_uncaught_exception_crash_or_hang(tmp_path):
    report = run_fuzz(cases=3000, seed=20161212, workers=2, timeout_s=30, folder=tmp_path)
    assert set(report["counts"]) == set(OUTCOMES)
    assert report["counts"]["uncaught exception"] == report["counts"]["crash"] == report["counts"]["hang"] == 0, \
        report["not_clean"][:5]
    assert report["counts"]["loaded"] > 0 and report["counts"]["clean error"] > 0
    assert len(report["by_seed_file"]) == len(seed_files(tmp_path / "again"))


def _reader_that_dies_or_stops(connection, memory_bytes):
    """A stand-in worker: a path ending in ``segv`` kills it, ``stop`` never answers."""
    import os
    import signal
    import time

    while True:
        path = connection.recv()
        if path is None:
            return
        if path.endswith("segv"):
            import faulthandler

            faulthandler.disable()  # no traceback dump: the signal is the point
            os.kill(os.getpid(), signal.SIGSEGV)
        if path.endswith("stop"):
            time.sleep(3600)
        connection.send(("loaded", ""))


def test_the_harness_reports_a_crash_and_a_hang():
    """A reader that kills its process is a crash, one that never returns is a hang, and the
    worker is replaced after each (the harness must see them, or its zeros would prove nothing)."""
    pool = _Pool(1, 2**31, target=_reader_that_dies_or_stops)
    try:
        outcome, message = pool.run(0, "case.segv", 10)
        assert (outcome, message) == ("crash", "worker died (signal 11)")
        assert pool.run(0, "case.stop", 1) == ("hang", "no answer within 1 s")
        assert pool.run(0, "case.ply", 10) == ("loaded", "")
    finally:
        pool.close()


def test_lzf_literal_runs_and_back_references():
    assert lzf_decompress(bytes([2]) + b"abc", 3) == b"abc"
    # "abc" then a reference 3 back of length 6: "abcabcabc" (overlapping copy)
    stream = bytes([2]) + b"abc" + bytes([(4 << 5) | 0, 2])
    assert lzf_decompress(stream, 9) == b"abcabcabc"
    for bad, expected in ((bytes([5]) + b"ab", 6), (bytes([(1 << 5), 9]), 3), (bytes([2]) + b"abc", 2)):
        try:
            lzf_decompress(bad, expected)
        except ValueError:
            continue
        raise AssertionError(f"{bad!r} decompressed")
