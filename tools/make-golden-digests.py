#!/usr/bin/env python3
"""Write tests/golden/feature_digests.json: the stored features of a handful of embedded objects,
as digests per part (cloudsig.features.extraction.feature_digests), for tests/test_golden.py.

Made once, on one machine, and checked on every CI run, which runs on other machines: the
objects are ones whose stored features came out identical under every OpenBLAS kernel and numpy
SIMD level this machine could emulate (docs/benchmarks.md, "The same numbers on every
machine"). Re-make it only when a change alters the features on purpose, and say so in the
commit.

    .venv/bin/python tools/make-golden-digests.py            # the default objects
    .venv/bin/python tools/make-golden-digests.py boot_003 ...
"""

from __future__ import annotations

import json
import platform
import sys
import tempfile
from datetime import date
from pathlib import Path

import numpy as np
import scipy
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from cloudsig.data.dataset import synthetic_object_cloud  # noqa: E402
from cloudsig.features.extraction import extract_features, feature_digests, feature_params  # noqa: E402
from cloudsig.provenance import code_version  # noqa: E402

#: Four CAD objects and one scan, identical under eight kernel / SIMD settings.
OBJECTS = ("boot_003", "gun_001", "knife_005", "shoe_001", "truck_003")
GOLDEN = ROOT / "tests" / "golden" / "feature_digests.json"


def digests(object_ids, config) -> dict[str, dict[str, str]]:
    """Per object, :func:`feature_digests` of its features under ``config`` (config.yaml)."""
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for object_id in object_ids:
            points, row = synthetic_object_cloud(object_id, config["dataset"], config["seed"], config["cloud"], tmp)
            features = extract_features(points, feature_params(config), row["seed"], source=row["source"])
            out[object_id] = feature_digests(features)
    return out


def main(argv: list[str]) -> None:
    config = yaml.safe_load((ROOT / "config.yaml").read_text(encoding="utf-8"))
    objects = argv or list(OBJECTS)
    payload = {
        "about": "Digests of the stored features of embedded objects under config.yaml "
                 "(tools/make-golden-digests.py; checked by tests/test_golden.py).",
        "made": {"date": date.today().isoformat(), "code": code_version(), "numpy": np.__version__,
                 "scipy": scipy.__version__, "machine": platform.machine()},
        "config": {key: config[key] for key in ("seed", "cloud", "normalization", "size_classes", "descriptors", "fits", "symmetry")},
        "objects": digests(objects, config),
    }
    GOLDEN.parent.mkdir(parents=True, exist_ok=True)
    GOLDEN.write_text(json.dumps(payload, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    print(f"wrote {GOLDEN.relative_to(ROOT)}: {len(objects)} objects")


if __name__ == "__main__":
    main(sys.argv[1:])
