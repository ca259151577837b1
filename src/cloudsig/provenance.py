"""The code version recorded in every output (package version and git commit)."""

from __future__ import annotations

import functools
import hashlib
import subprocess
from pathlib import Path

from cloudsig import __version__


@functools.lru_cache(maxsize=1)
def code_version() -> dict[str, str]:
    """``{"cloudsig": version, "git": commit}``; the commit is ``"unknown"`` outside a checkout."""
    root = Path(__file__).resolve().parents[2]
    try:
        commit = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True, text=True, check=True, timeout=5,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = "unknown"
    return {"cloudsig": __version__, "git": commit}


#: The modules whose code decides each stage's numbers (the roots of :func:`code_digest`).
STAGE_MODULES: dict[str, tuple[str, ...]] = {
    "dataset": ("cloudsig.data.dataset",),
    "cloud": ("cloudsig.data.clouds",),
    "features": ("cloudsig.features.extraction",),
    "invariance": ("cloudsig.features.invariance",),
    "stability": ("cloudsig.features.stability",),
    "ablation": ("cloudsig.learning.analyses.ablation",),
    "matrix": ("cloudsig.features.matrices",),
    "learning": ("cloudsig.learning.study",),
    "final_model": ("cloudsig.recognizer.final_model",),
    "population": ("cloudsig.features.populations",),
    "recognizer": ("cloudsig.recognizer.training", "cloudsig.recognizer.persistence", "cloudsig.recognizer.card"),
    "figures": ("cloudsig.figures", "cloudsig.figures.plots", "cloudsig.figures.contact_sheet"),
    "reproduction": ("cloudsig.reproduction",),
}


def _package_root() -> Path:
    return Path(__file__).resolve().parent


def _module_file(module: str, root: Path) -> Path | None:
    """The source file of a ``cloudsig`` module (a package's ``__init__.py``), or None."""
    parts = module.split(".")
    if parts[0] != "cloudsig":
        return None
    base = root.joinpath(*parts[1:])
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


@functools.cache
def _imported_modules(path: Path, module: str) -> frozenset[str]:
    """Every ``cloudsig`` module the file imports, at any depth of its code (imports inside
    functions count: they run when the function does), with the packages that hold them."""
    import ast

    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            found.add(base)
            found.update(f"{base}.{alias.name}" for alias in node.names)
    closed = set()
    for name in found:
        parts = name.split(".")
        closed.update(".".join(parts[:i]) for i in range(1, len(parts) + 1))
    return frozenset(name for name in closed if name.split(".")[0] == "cloudsig")


def _package_modules(package: str, folder: Path) -> list[str]:
    """Every module of a package, its sub-packages' modules included."""
    names = []
    for path in sorted(folder.rglob("*.py")):
        parts = path.relative_to(folder).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if parts:
            names.append(".".join((package, *parts)))
    return names


def module_closure(roots: tuple[str, ...], root: Path | None = None) -> dict[str, Path]:
    """The ``cloudsig`` modules ``roots`` import, directly or not, with their source files."""
    base = _package_root() if root is None else Path(root)
    files: dict[str, Path] = {}
    pending = list(roots)
    while pending:
        module = pending.pop()
        if module in files:
            continue
        path = _module_file(module, base)
        if path is None:
            continue
        files[module] = path
        if path.name == "__init__.py" and module in roots:
            pending += _package_modules(module, path.parent)
        pending += sorted(_imported_modules(path, module) - set(files))
    return files


@functools.cache
def _cached_digest(roots: tuple[str, ...], root: str) -> str:
    files = module_closure(roots, Path(root))
    hasher = hashlib.blake2b(digest_size=10)
    for module in sorted(files):
        hasher.update(module.encode() + b"\0" + files[module].read_bytes() + b"\0")
    return hasher.hexdigest()


def code_digest(stage: str, root: str | Path | None = None) -> str:
    """A hash of the source of every module that decides ``stage``'s numbers.

    The roots are :data:`STAGE_MODULES` ``[stage]``; every ``cloudsig`` module they import (at
    any depth, imports inside functions included) is hashed too, so an edit to, say,
    ``cloudsig.features.fitting`` changes the digest of ``features`` but not of ``figures``.
    A root that is a package (``cloudsig.figures``) takes all of its modules, those of its
    sub-packages included. ``root`` is the
    package folder to read (this installation's by default).
    """
    return _cached_digest(STAGE_MODULES[stage], str(_package_root() if root is None else Path(root)))
