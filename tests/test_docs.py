"""The documentation's assembled pages are what their sources assemble to."""

import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_deviations_md_is_the_assembly_of_its_fragments(tmp_path):
    """docs/deviations.md is generated from docs/deviations.d/ by tools/merge-deviations.sh: an
    edit made to the page alone would be lost at the next assembly."""
    (tmp_path / "tools").mkdir()
    shutil.copy(ROOT / "tools" / "merge-deviations.sh", tmp_path / "tools")
    shutil.copytree(ROOT / "docs" / "deviations.d", tmp_path / "docs" / "deviations.d")
    subprocess.run(["bash", str(tmp_path / "tools" / "merge-deviations.sh")], check=True, capture_output=True)
    assembled = (tmp_path / "docs" / "deviations.md").read_text(encoding="utf-8")
    assert assembled == (ROOT / "docs" / "deviations.md").read_text(encoding="utf-8"), (
        "docs/deviations.md differs from its fragments: edit docs/deviations.d/ and run tools/merge-deviations.sh")
