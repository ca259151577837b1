"""The package's floors: a module imports only from the floors below its own (docs/design.md).

Each unit is a top-level module or package of ``cloudsig`` (``learning`` counts by its
sub-packages). Imports inside functions count: they run when the function does. A unit may
import itself and anything on a lower floor; an import of its own floor or one above is an
upward import, and the test names it.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "cloudsig"

#: Lowest first. The ground floor knows no other cloudsig module but its own floor-mates' below.
FLOORS: list[set[str]] = [
    {"errors", "caveats", "precision", "rotations", "pointsets", "progress"},
    {"atomic"},
    {"tabular", "batches", "provenance", "catalog"},
    {"data"},
    {"config", "features"},
    {"determinism", "learning.estimators", "learning.columns"},
    {"learning.metrics"},
    {"learning.models"},
    {"learning.model_selection"},
    {"learning.analyses"},
    {"learning.study", "learning"},  # the package's facade loads every floor's names lazily
    {"recognizer", "reproduction"},
    {"figures"},
    {"bench"},
    {"plan", "api"},
    {"cli"},
]
FLOOR_OF = {unit: level for level, units in enumerate(FLOORS) for unit in units}


def unit_of(module: str) -> str:
    """``cloudsig.learning.metrics.weka`` -> ``learning.metrics``; ``cloudsig.data.scan`` -> ``data``."""
    parts = module.split(".")[1:]
    if not parts:
        return ""
    if parts[0] == "learning" and len(parts) > 1:
        return f"learning.{parts[1]}"
    return parts[0]


def module_name(path: Path, root: Path) -> str:
    parts = path.relative_to(root.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imported(path: Path, module: str, root: Path) -> set[str]:
    """Every cloudsig module the file imports (relative imports resolved; ``from package import
    name`` is the module ``package.name`` when that is a module, else ``package``)."""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(anchor + ([base] if base else []))
            found.update(f"{base}.{alias.name}" if is_module(f"{base}.{alias.name}", root) else base
                         for alias in node.names)
    return {name for name in found if name.startswith("cloudsig.")}


def is_module(name: str, root: Path) -> bool:
    base = root.joinpath(*name.split(".")[1:])
    return base.with_suffix(".py").is_file() or (base / "__init__.py").is_file()


def upward_imports(root: Path) -> list[str]:
    """``"importer -> imported"`` for every import that does not go to a lower floor."""
    problems = []
    for path in sorted(root.rglob("*.py")):
        module = module_name(path, root)
        own = unit_of(module)
        if own == "":
            continue  # the package's __init__ loads its public names lazily, by string
        for target in sorted(imported(path, module, root)):
            other = unit_of(target)
            if other in ("", own):
                continue
            if own not in FLOOR_OF or other not in FLOOR_OF:
                problems.append(f"{module} -> {target} (unit without a floor: add it to FLOORS)")
            elif FLOOR_OF[other] >= FLOOR_OF[own]:
                problems.append(f"{module} -> {target}")
    return problems


def test_no_module_imports_upward():
    assert upward_imports(PACKAGE) == []


def test_every_unit_has_a_floor():
    units = {unit_of(module_name(p, PACKAGE)) for p in PACKAGE.rglob("*.py")} - {""}
    assert units <= set(FLOOR_OF), sorted(units - set(FLOOR_OF))


@pytest.mark.parametrize(("importer", "statement"), [
    ("features/extra.py", "from cloudsig.figures.tables import to_markdown\n"),
    ("learning/estimators/extra.py", "def f():\n    from cloudsig.learning.models import build_model\n"),
    ("learning/metrics/extra.py", "from cloudsig.learning.metrics import weka\nfrom cloudsig.learning.study import read_matrix\n"),
])
def test_the_check_finds_an_upward_import(tmp_path, importer, statement):
    copy = tmp_path / "cloudsig"
    target = copy / importer
    target.parent.mkdir(parents=True)
    target.write_text(statement)
    problems = upward_imports(copy)
    assert len(problems) == 1 and problems[0].startswith(module_name(target, copy)), problems
