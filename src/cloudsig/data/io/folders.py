"""Dataset folders: :func:`scan_dataset` lists ``<root>/<class>/[train|test/]<name>.<ext>``,
:func:`object_id_from_path` names each object."""

from __future__ import annotations

import hashlib
import os
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from cloudsig.data.io.common import DEFAULT_EXTENSIONS
from cloudsig.errors import ConfigError

_SPLITS = ("train", "test")


@dataclass(frozen=True)
class DatasetEntry:
    """One object file of a user dataset: id, class label, file, split (train/test/all)."""

    object_id: str
    class_name: str
    path: Path
    split: str
    #: a regular file (symlinks followed); a FIFO, socket or device is listed so that the
    #: manifest can exclude or refuse it with its reason, never read
    regular: bool = True


def _safe_part(part: str) -> str:
    """Map one path component to ``[A-Za-z0-9_]``; non-ASCII/undecodable names get a hash suffix."""
    raw = os.fsencode(part)
    text = raw.decode("utf-8", errors="replace")
    safe = re.sub(r"[^A-Za-z0-9_]", "_", text) or "_"
    if not raw.isascii():
        safe += "_" + hashlib.blake2b(raw, digest_size=4).hexdigest()
    return safe


def object_id_from_path(relative_path: str | os.PathLike[str]) -> str:
    """Stable, filename-safe object id from a path relative to the dataset root.

    The extension and a ``train``/``test`` folder level below the first (class) folder are
    dropped, the remaining components joined by ``__``:
    ``"chair/train/chair_0001.off" -> "chair__chair_0001"``. Characters outside
    ``[A-Za-z0-9_]`` become ``_``; a component with non-ASCII or undecodable bytes (works on
    ``os.fsencode``, so surrogate-escaped names are fine) gets an 8-hex blake2b suffix of its raw
    bytes, so two names differing only in such characters keep distinct ids.
    """
    text = os.fsdecode(relative_path).replace("\\", "/")
    parts = [p for p in text.split("/") if p not in ("", ".")]
    if not parts:
        raise ValueError(f"empty relative path {relative_path!r}")
    stem = parts[-1]
    dot = stem.rfind(".")
    if dot > 0:
        stem = stem[:dot]
    # The first folder is the class, even if it is called "test"; a split level below it is dropped.
    folders = parts[:1] + [p for p in parts[1:-1] if p.lower() not in _SPLITS]
    if len(parts) == 1:
        folders = []
    return "__".join(_safe_part(p) for p in [*folders, stem])


def _visible(entries: Iterable[os.DirEntry[str]]) -> list[os.DirEntry[str]]:
    return sorted(
        (e for e in entries if not e.name.startswith(".")), key=lambda e: os.fsencode(e.name)
    )


def scan_dataset(
    root: str | os.PathLike[str], extensions: Sequence[str] = DEFAULT_EXTENSIONS
) -> list[DatasetEntry]:
    """List the objects of a user dataset laid out as ``<root>/<class>/[train|test/]<name>.<ext>``.

    The class label is the first folder; files in a ``train`` or ``test`` subfolder get that split,
    files directly in the class folder get ``"all"``. Other subfolders and hidden files are ignored;
    extensions match case-insensitively. Entries are sorted by their path bytes, so the order is
    the same on every machine and locale. A matching name that is not a regular file (a FIFO,
    socket, device, broken symlink or a symlink to one of those) is listed with
    ``regular=False``: the manifest excludes or refuses it with the reason. Raises
    :class:`ConfigError` (key ``dataset.root``) if the root is missing, holds no matching file, or
    two files map to the same object id.
    """
    base = Path(root)
    if not base.is_dir():
        raise ConfigError("dataset.root", f"folder {str(base)!r} does not exist")
    wanted = {e.lower() if e.startswith(".") else "." + e.lower() for e in extensions}
    found: list[tuple[bytes, DatasetEntry]] = []

    def add(entry: os.DirEntry[str], class_name: str, split: str, relative: str) -> None:
        if entry.is_dir() or os.path.splitext(entry.name)[1].lower() not in wanted:
            return
        found.append(
            (
                os.fsencode(relative),
                DatasetEntry(
                    object_id_from_path(relative), class_name, Path(entry.path), split, entry.is_file()
                ),
            )
        )

    with os.scandir(base) as classes:
        for class_dir in _visible(classes):
            if not class_dir.is_dir():
                continue
            with os.scandir(class_dir.path) as items:
                for item in _visible(items):
                    if item.name.lower() in _SPLITS and item.is_dir():
                        with os.scandir(item.path) as files:
                            for f in _visible(files):
                                add(
                                    f,
                                    class_dir.name,
                                    item.name.lower(),
                                    f"{class_dir.name}/{item.name}/{f.name}",
                                )
                    else:
                        add(item, class_dir.name, "all", f"{class_dir.name}/{item.name}")
    if not found:
        raise ConfigError(
            "dataset.root", f"no files with extensions {sorted(wanted)} under {str(base)!r}"
        )
    found.sort(key=lambda pair: pair[0])
    entries = [entry for _, entry in found]
    seen: dict[str, Path] = {}
    for entry in entries:
        if entry.object_id in seen:
            raise ConfigError(
                "dataset.root",
                f"files {str(seen[entry.object_id])!r} and {str(entry.path)!r} map to the same "
                f"object id "
                f"{entry.object_id!r}; rename one",
            )
        seen[entry.object_id] = entry.path
    return entries
