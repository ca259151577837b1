#!/usr/bin/env python3
"""Make a large folder dataset of symlinks to one file, to time Snakemake's planning at scale.

    tools/symlink-dataset.py FILE OUT --classes 50 --per-class 1000
    snakemake -n --quiet all --configfile big.yaml    # big.yaml: dataset.kind folder, root OUT

Every link points at FILE (e.g. one ModelNet10 ``.pcd``), so the dataset costs no disk space;
only the directory listing and the DAG are exercised (docs/performance.md, the 50 000-object
dry run).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("file", type=Path, help="the file every link points at")
    parser.add_argument("out", type=Path, help="dataset root to create (<out>/<class>/<name><ext>)")
    parser.add_argument("--classes", type=int, default=50, help="number of class folders")
    parser.add_argument("--per-class", type=int, default=1000, help="links per class folder")
    args = parser.parse_args(argv)
    target = args.file.resolve()
    for c in range(args.classes):
        folder = args.out / f"class_{c:02d}"
        folder.mkdir(parents=True, exist_ok=True)
        for i in range(args.per_class):
            link = folder / f"obj_{i:05d}{target.suffix}"
            if not link.is_symlink():
                os.symlink(target, link)
    print(f"{args.classes * args.per_class} links under {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
