"""``python -m cloudsig.bench measure CLOUD.npy RATE MODE PARAMS.json``: one measurement in a fresh
process, JSON on stdout (the child of :func:`cloudsig.bench.measure_in_subprocess`).

The benchmarks themselves run from the command line, ``cloudsig bench features|all``
(:mod:`cloudsig.cli`, which sits above this package).
"""

from __future__ import annotations

import sys

if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] != "measure":
        sys.exit("usage: python -m cloudsig.bench measure CLOUD.npy RATE MODE PARAMS.json "
                 "(the benchmarks run with `cloudsig bench features|all`)")
    from cloudsig.bench.features import _child

    sys.exit(_child(sys.argv[2:]))
