"""``python -m cloudsig.bench measure CLOUD.npy RATE MODE PARAMS.json``: one measurement in a fresh
process, JSON on stdout (the child of :func:`cloudsig.bench.measure_in_subprocess`).

``python -m cloudsig.bench [features|all] [options]`` is ``cloudsig bench ...`` (its defaults:
``--config config.yaml`` etc., see ``cloudsig bench --help``).
"""

from __future__ import annotations

import sys

if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "measure":
        from cloudsig.bench.features import _child

        sys.exit(_child(sys.argv[2:]))
    from cloudsig.cli import main

    sys.exit(main(["bench", *(sys.argv[1:] or ["features"])]))
