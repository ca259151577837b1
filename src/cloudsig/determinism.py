"""Do other machines store the same features? Re-computation under other kernel settings.

OpenBLAS chooses its kernels by processor and numpy its SIMD code paths; both can be forced to
those of another x86-64 machine on this one (``OPENBLAS_CORETYPE``,
``NPY_DISABLE_CPU_FEATURES``). :func:`check_determinism` re-computes objects of the embedded
dataset, cloud and every stored feature, once per setting, each setting in a fresh Python
process (the variables are read when the libraries load), and compares the per-part digests of
:func:`cloudsig.features.extraction.feature_digests` with those of this machine's own setting.
A part that differs is named (``D2.gauss``, ``cloud``, ...), so a user can see what their
machine would compute differently before trusting a comparison with published numbers
(docs/deviations.md, "The same numbers on every machine").

``cloudsig check-determinism`` is the command line; ``tests/test_golden.py`` uses
:func:`object_digests` under two emulated settings.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

__all__ = ["SETTINGS", "SettingReport", "check_determinism", "every_kth_object", "object_digests"]

#: The emulated machines: environment variables that pick another processor's kernels.
#: ``native`` is this machine as it is. A setting this processor cannot run (SkylakeX's
#: AVX-512 kernels on a machine without AVX-512) is reported as not runnable.
SETTINGS: dict[str, dict[str, str]] = {
    "native": {},
    "openblas-haswell": {"OPENBLAS_CORETYPE": "Haswell"},
    "openblas-skylakex": {"OPENBLAS_CORETYPE": "SkylakeX"},
    "openblas-zen": {"OPENBLAS_CORETYPE": "Zen"},
    "openblas-sandybridge": {"OPENBLAS_CORETYPE": "SandyBridge"},
    "openblas-prescott": {"OPENBLAS_CORETYPE": "Prescott"},
    "openblas-nehalem": {"OPENBLAS_CORETYPE": "Nehalem"},
    "numpy-x86-64-v3": {"NPY_DISABLE_CPU_FEATURES": "X86_V4"},
    "numpy-x86-64-v2": {"NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4"},
}


@dataclass
class SettingReport:
    """What one setting computed differently from the reference: per object, the parts whose
    digests differ; ``error`` when the setting could not run on this processor."""

    setting: str
    objects: int = 0
    differing: dict[str, list[str]] = field(default_factory=dict)
    error: str | None = None

    @property
    def identical(self) -> int:
        return self.objects - len(self.differing)


def every_kth_object(object_ids: Sequence[str], k: int, offset: int = 0) -> list[str]:
    """Every ``k``-th of the sorted ``object_ids``, from position ``offset``: a sample chosen
    without looking at how stable the objects are."""
    if int(k) < 1:
        raise ValueError(f"k must be a positive integer, got {k!r}")
    return sorted(object_ids)[int(offset) :: int(k)]


def embedded_object_ids(config: Mapping[str, Any]) -> list[str]:
    """The object ids of the embedded dataset of ``config`` (its plan, Table 3.1)."""
    from cloudsig.data.generator import dataset_plan

    dataset = config["dataset"]
    if dataset.get("kind", "synthetic") != "synthetic":
        raise ValueError("check-determinism re-makes objects of the embedded dataset (dataset.kind: synthetic), "
                         f"not of dataset.kind: {dataset.get('kind')}")
    plan = dataset_plan(int(config["seed"]), scan_fraction=float(dataset.get("scan_fraction", 0.3)),
                        classes=dataset.get("classes"), instances_per_class=dataset.get("max_per_class"))
    return [spec.object_id for spec in plan]


def object_digests(config: Mapping[str, Any], object_ids: Sequence[str]) -> dict[str, dict[str, str]]:
    """Per object, the digests of its cloud and stored features under ``config`` (a workflow
    configuration), computed in this process as the workflow computes them."""
    from cloudsig.data.dataset import synthetic_object_cloud
    from cloudsig.features.extraction import extract_features, feature_digests, feature_params

    params = feature_params(config)
    out: dict[str, dict[str, str]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for object_id in object_ids:
            points, row = synthetic_object_cloud(object_id, config["dataset"], config["seed"], config["cloud"], tmp)
            out[object_id] = feature_digests(extract_features(points, params, row["seed"], source=row["source"]))
    return out


def digests_under(setting: str, config: Mapping[str, Any], object_ids: Sequence[str],
                  timeout_s: float = 3600.0) -> dict[str, dict[str, str]]:
    """:func:`object_digests` computed in a fresh process under the environment of
    ``setting`` (one of :data:`SETTINGS`), with one BLAS thread.

    Raises
    ------
    RuntimeError
        The process failed (a kernel this processor cannot run dies with an illegal
        instruction), with its exit status and the end of its error output.
    """
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", **SETTINGS[setting]}
    request = json.dumps({"config": config, "objects": list(object_ids)}, default=str)
    done = subprocess.run([sys.executable, "-m", "cloudsig.determinism"], input=request, env=env,
                          capture_output=True, text=True, timeout=timeout_s)
    if done.returncode != 0:
        raise RuntimeError(f"setting {setting} failed (exit status {done.returncode}): {done.stderr[-500:].strip()}")
    return json.loads(done.stdout)


def compare(reference: Mapping[str, Mapping[str, str]], other: Mapping[str, Mapping[str, str]]) -> dict[str, list[str]]:
    """Per object of ``reference``, the parts whose digests differ in ``other`` (objects with
    no difference are left out)."""
    differing = {}
    for object_id, parts in reference.items():
        theirs = other.get(object_id, {})
        keys = sorted(set(parts) | set(theirs))
        bad = [key for key in keys if parts.get(key) != theirs.get(key)]
        if bad:
            differing[object_id] = bad
    return differing


def check_determinism(config: Mapping[str, Any], object_ids: Sequence[str], settings: Sequence[str],
                      jobs: int = 2) -> list[SettingReport]:
    """Re-compute ``object_ids`` under ``native`` and each of ``settings`` (``jobs`` processes
    at a time) and report, per setting, what differs from ``native``."""
    unknown = [s for s in settings if s not in SETTINGS]
    if unknown:
        raise ValueError(f"unknown settings {unknown}; known: {', '.join(SETTINGS)}")
    wanted = ["native", *[s for s in settings if s != "native"]]
    with ThreadPoolExecutor(max_workers=max(1, int(jobs))) as pool:
        futures = {s: pool.submit(digests_under, s, config, object_ids) for s in wanted}
    reference = futures["native"].result()
    reports = []
    for setting in wanted[1:]:
        report = SettingReport(setting, objects=len(object_ids))
        try:
            report.differing = compare(reference, futures[setting].result())
        except RuntimeError as error:
            report.error, report.objects = str(error), 0
        reports.append(report)
    return reports


def format_reports(reports: Sequence[SettingReport]) -> str:
    """A plain-text table of :func:`check_determinism`'s reports, differing parts listed."""
    lines = [f"{'setting':<24} {'identical objects':>18}  differing parts"]
    for r in reports:
        if r.error is not None:
            lines.append(f"{r.setting:<24} {'not runnable':>18}  {r.error.splitlines()[0][:90]}")
            continue
        parts = "; ".join(f"{o}: {', '.join(p)}" for o, p in sorted(r.differing.items())) or "-"
        lines.append(f"{r.setting:<24} {f'{r.identical} of {r.objects}':>18}  {parts}")
    return "\n".join(lines)


def _worker() -> None:
    """Read ``{"config": ..., "objects": [...]}`` from stdin, write the digests to stdout."""
    request = json.loads(sys.stdin.read())
    json.dump(object_digests(request["config"], request["objects"]), sys.stdout)


if __name__ == "__main__":
    _worker()
