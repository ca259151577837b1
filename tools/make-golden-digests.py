#!/usr/bin/env python3
"""Write tests/golden/feature_digests.json: the stored features of every 15th embedded object
(20 of the 300, scans among them, chosen by position, not by how stable they are), as digests
per part (cloudsig.features.extraction.feature_digests), for tests/test_golden.py.

Made once, on one machine, and checked on every CI run, on the CI machine's own kernels and
under two emulated ones (cloudsig.determinism). Re-make it only when a change alters the
features on purpose, and say so in the commit.

    .venv/bin/python tools/make-golden-digests.py
"""

from __future__ import annotations

import json
import platform
import sys
from datetime import date
from pathlib import Path

import numpy as np
import scipy
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from cloudsig.determinism import embedded_object_ids, every_kth_object, object_digests  # noqa: E402
from cloudsig.provenance import code_version  # noqa: E402

#: Every GOLDEN_EVERY-th object of the sorted ids of the embedded dataset.
GOLDEN_EVERY = 15
GOLDEN = ROOT / "tests" / "golden" / "feature_digests.json"


def main() -> None:
    config = yaml.safe_load((ROOT / "config.yaml").read_text(encoding="utf-8"))
    objects = every_kth_object(embedded_object_ids(config), GOLDEN_EVERY)
    payload = {
        "about": "Digests of the stored features of embedded objects under config.yaml "
                 "(tools/make-golden-digests.py; checked by tests/test_golden.py).",
        "made": {"date": date.today().isoformat(), "code": code_version(), "numpy": np.__version__,
                 "scipy": scipy.__version__, "machine": platform.machine()},
        "config": {key: config[key] for key in ("seed", "cloud", "normalization", "size_classes", "descriptors", "fits", "symmetry")},
        "every": GOLDEN_EVERY,
        "objects": object_digests(config, objects),
    }
    GOLDEN.parent.mkdir(parents=True, exist_ok=True)
    GOLDEN.write_text(json.dumps(payload, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    print(f"wrote {GOLDEN.relative_to(ROOT)}: {len(objects)} objects")


if __name__ == "__main__":
    main()
