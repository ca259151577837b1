"""Bad input, through the real workflow and through the library.

Each bad file is written into a folder dataset ``<root>/<class>/<name>.<ext>`` in a temporary
directory, next to a few good objects (meshes of the embedded generator). With
``dataset.on_bad_object: fail`` the manifest stage stops with one line
``cloudsig error in rule manifest: <file>: <reason>`` and leaves no output behind; with
``skip`` the whole run (manifest → clouds → features → matrix → one model run) finishes and
every bad file is listed in ``results/dataset/excluded.tsv`` with its reason, while the files
that are odd but usable (ModelNet's OFF header quirk, a coplanar cloud, 50 % duplicate points,
a single-object class) end up in the matrix, which holds no NaN.

The workflow runs are marked slow; the library-level checks of the same files are not.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import textwrap
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from workflow_copy import copy_workflow

from cloudsig.data.generator import generate_object
from cloudsig.data.io import (
    PointCloud,
    load_geometry,
    validate_points,
    write_ply_mesh,
    write_ply_points,
)
from cloudsig.data.mesh import Mesh
from cloudsig.errors import BadInputError, ConfigError

SMALL = "tests/configs/small.yaml"
DATA = Path(__file__).parent / "data"

#: Good objects of every test dataset: class -> generator seeds.
GOOD = {"wine_glass": (11, 12), "mug": (21, 22), "clip": (31, 32)}


# --------------------------------------------------------------------------------------------
# the files
# --------------------------------------------------------------------------------------------


def _xyz(path: Path, points: np.ndarray) -> None:
    path.write_text("\n".join(" ".join(repr(float(v)) for v in row) for row in points) + "\n")


def _truncated_ply(path: Path) -> None:
    write_ply_mesh(path, generate_object("mug", 5))
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 3])  # the header still promises every vertex and face


def _garbage(path: Path) -> None:
    path.write_bytes(np.random.default_rng(7).integers(0, 256, 4096, dtype=np.uint8).tobytes())


def _nan_inf(path: Path) -> None:
    points = np.random.default_rng(1).random((200, 3))
    points[5, 0] = np.nan
    points[9, 2] = np.inf
    _xyz(path, points)


def _degenerate_faces(path: Path) -> None:
    vertices = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [0, 1, 1]], dtype=float) * 0.1
    faces = np.array([[0, 1, 2], [3, 3, 3], [0, 0, 4], [1, 2, 0]])  # collinear or repeated corners
    write_ply_mesh(path, Mesh(vertices, faces))


def _collinear(path: Path) -> None:
    t = np.random.default_rng(2).random(200)
    _xyz(path, np.outer(t, [0.1, 0.2, 0.3]) + [0.05, 0.0, 0.0])


def _coplanar(path: Path) -> None:
    uv = np.random.default_rng(3).random((400, 2)) * 0.2
    _xyz(path, np.column_stack([uv, np.full(len(uv), 0.05)]))


def _duplicates(path: Path) -> None:
    from cloudsig.data.sampling import sample_surface

    half = sample_surface(generate_object("mug", 23), 200, np.random.default_rng(4))
    _xyz(path, np.concatenate([half, half]))  # every point twice: 50 % duplicates


def _huge_count(path: Path) -> None:
    """A binary PLY whose header declares 10^9 vertices, in a sparse file of 8 MB."""
    with open(path, "wb") as handle:
        handle.write(b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
                     b"property double x\nproperty double y\nproperty double z\nend_header\n")
        handle.truncate(8 * 2**20)


def _good_mesh_bytes(path: Path) -> None:
    write_ply_mesh(path, generate_object("mug", 24))


#: Bad files: case -> (path relative to the root, as bytes; writer; object id; reason pattern).
BAD: dict[str, tuple[bytes, Callable[[Path], None], str, str]] = {
    "empty file": (b"mug/empty.off", lambda p: p.write_bytes(b""), "mug__empty", r"empty file"),
    "truncated PLY": (
        b"mug/truncated.ply", _truncated_ply, "mug__truncated", r"truncated: header declares \d+ vertices"
    ),
    "binary garbage": (
        b"clip/garbage.stl", _garbage, "clip__garbage", r"cannot parse as STL"
    ),
    "NaN / inf coordinates": (
        b"clip/nan_inf.xyz", _nan_inf, "clip__nan_inf", r"2 points have NaN or infinite coordinates"
    ),
    "fewer than 4 points": (
        b"wine_glass/three.xyz",
        lambda p: _xyz(p, np.random.default_rng(5).random((3, 3))),
        "wine_glass__three",
        r"fewer than 4 distinct points",
    ),
    "all points identical": (
        b"wine_glass/identical.xyz",
        lambda p: _xyz(p, np.tile([0.1, 0.2, 0.3], (100, 1))),
        "wine_glass__identical",
        r"fewer than 4 distinct points",
    ),
    "collinear": (b"mug/collinear.xyz", _collinear, "mug__collinear", r"all points are collinear"),
    "degenerate faces only": (
        b"clip/degenerate.ply", _degenerate_faces, "clip__degenerate", r"zero total surface area"
    ),
    "PLY that crashed open3d": (
        b"mug/open3d_segfault.ply",
        lambda p: shutil.copy(DATA / "open3d_segfault.ply", p),
        "mug__open3d_segfault",
        r"truncated: the faces run past the end of the file",
    ),
    "huge declared count": (
        b"clip/huge_count.ply", _huge_count, "clip__huge_count", r"truncated: header declares 1000000000 vertices"
    ),
    "coordinates of 1e308": (
        b"clip/huge_coordinates.xyz",
        lambda p: _xyz(p, np.random.default_rng(6).random((50, 3)) * 1e308),
        "clip__huge_coordinates",
        r"coordinates too large",
    ),
    "non-UTF-8 file name": (
        b"mug/caf\xe9.ply", _good_mesh_bytes, "mug__caf__", r"file name is not valid UTF-8"
    ),
    # a reader that opened these would wait for a writer, or read forever
    "FIFO with a mesh extension": (
        b"clip/pipe.off", os.mkfifo, "clip__pipe", r"not a regular file: a named pipe \(FIFO\)"
    ),
    "symlink to /dev/zero": (
        b"mug/zero.ply", lambda p: os.symlink("/dev/zero", p), "mug__zero", r"not a regular file: a character device"
    ),
}

#: Odd but usable files: case -> (relative path, writer, object id).
USABLE: dict[str, tuple[bytes, Callable[[Path], None], str]] = {
    "OFF with the ModelNet header quirk (one-object class)": (
        b"cube/modelnet_quirk_cube.off",
        lambda p: shutil.copy(DATA / "modelnet_quirk_cube.off", p),
        "cube__modelnet_quirk_cube",
    ),
    "coplanar cloud": (b"wine_glass/coplanar.xyz", _coplanar, "wine_glass__coplanar"),
    "50 % duplicate points": (b"mug/duplicates.xyz", _duplicates, "mug__duplicates"),
}


def _place(root: Path, relative: bytes, writer: Callable[[Path], None]) -> Path:
    path = Path(os.fsdecode(os.path.join(os.fsencode(root), relative)))
    path.parent.mkdir(parents=True, exist_ok=True)
    writer(path)
    return path


def make_dataset(root: Path, good: dict[str, tuple[int, ...]] = GOOD) -> Path:
    for class_name, seeds in good.items():
        for seed in seeds:
            _place(root, f"{class_name}/{class_name}_{seed}.ply".encode(), lambda p, c=class_name, s=seed: write_ply_mesh(p, generate_object(c, s)))
    return root


def printable(path: Path) -> str:
    return os.fsencode(path).decode("utf-8", errors="backslashreplace")


# --------------------------------------------------------------------------------------------
# running the workflow in a temporary copy
# --------------------------------------------------------------------------------------------


def write_overlay(workdir: Path, root: Path, on_bad_object: str) -> Path:
    bins = "\n".join(f"  {d}: {{sampling_rate: 0.5, bins: 16}}" for d in
                     ("D1", "D2", "A1", "A2", "T1", "T2", "Ar1", "Ar2", "V1", "V2"))
    overlay = workdir / "tests/configs/robustness.yaml"
    overlay.write_text(
        textwrap.dedent(
            f"""\
            dataset:
              kind: folder
              root: {json.dumps(str(root))}
              units: m
              on_bad_object: {on_bad_object}
              classes: null
              max_per_class: null
            cloud:
              n_points: 300
            invariance: {{n_objects: 1, n_trials: 1}}
            learning:
              models: [tree]
            evaluation:
              protocol: cv
              cv: {{folds: 3, repeats: 1}}
            descriptors:
            """
        )
        + bins
        + "\n"
    )
    return overlay


def snakemake(workdir: Path, targets: list[str], overlay: Path, timeout: int = 600) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "snakemake", "-j2", *targets, "--configfile", SMALL, str(overlay)]
    return subprocess.run(command, cwd=workdir, capture_output=True, text=True, timeout=timeout,
                          errors="backslashreplace")


def temp_files(results: Path) -> list[Path]:
    return [p for p in results.rglob("*") if p.name.endswith(".tmp")] if results.exists() else []


# --------------------------------------------------------------------------------------------
# library level: each file's own error (fast)
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", list(BAD))
def test_bad_file_gives_one_line_error_naming_it(tmp_path, case):
    from cloudsig.data.dataset import folder_manifest

    relative, writer, object_id, reason = BAD[case]
    root = make_dataset(tmp_path / "data", {"wine_glass": (11,)})
    path = _place(root, relative, writer)
    dataset = {"kind": "folder", "root": str(root), "units": "m", "on_bad_object": "fail"}
    with pytest.raises(BadInputError) as error:
        folder_manifest(dataset, 1)
    message = str(error.value)
    assert "\n" not in message
    assert message.startswith(f"{printable(path)}: ")
    assert re.search(reason, error.value.reason), message

    rows, excluded = folder_manifest({**dataset, "on_bad_object": "skip"}, 1)
    assert [row["object_id"] for row in rows] == ["wine_glass__wine_glass_11"]
    assert len(excluded) == 1 and excluded[0]["path"] == printable(path)
    assert excluded[0]["object_id"].startswith(object_id)
    assert re.search(reason, excluded[0]["reason"])


@pytest.mark.parametrize("ext", ["off", "ply", "obj", "stl"])
def test_binary_garbage_with_any_mesh_extension(tmp_path, ext):
    path = tmp_path / f"garbage.{ext}"
    _garbage(path)
    with pytest.raises(BadInputError, match=rf"^{re.escape(str(path))}: cannot parse as {ext.upper()}"):
        load_geometry(path)


def test_nan_in_a_binary_ply_cloud(tmp_path):
    points = np.random.default_rng(0).random((50, 3))
    points[3] = [np.nan, 0.0, np.inf]
    write_ply_points(tmp_path / "nan.ply", points)
    with pytest.raises(BadInputError, match="1 points have NaN or infinite coordinates"):
        load_geometry(tmp_path / "nan.ply")


def test_usable_odd_files_give_finite_features(tmp_path, feature_params):
    from cloudsig.data.clouds import make_cloud
    from cloudsig.features.extraction import VECTORS, extract_features, failed_fits
    from cloudsig.features.matrices import attribute_values

    for case, (relative, writer, _) in USABLE.items():
        path = _place(tmp_path, relative, writer)
        geometry = load_geometry(path)
        source = "mesh" if not isinstance(geometry, PointCloud) else "cloud"
        points = make_cloud({"path": str(path), "source": source, "seed": 3}, {"n_points": 300, "method": "uniform"})
        features = extract_features(points, feature_params, 3, source=str(path))
        for vector in VECTORS:
            assert failed_fits(features, vector) == [], case
            values = attribute_values(features, vector)[1:]
            assert np.isfinite(values).all(), case
        if case == "coplanar cloud":
            for descriptor in ("V1", "V2"):  # every tetrahedron is flat: all mass in the first bin
                probabilities = features["descriptors"][descriptor]["histogram"]["probabilities"]
                assert probabilities[0] == pytest.approx(1.0)


def test_collinear_check_is_exact_and_cheap():
    rng = np.random.default_rng(0)
    line = np.outer(rng.random(1000), [1.0, -2.0, 0.5]) + 3.0
    with pytest.raises(BadInputError, match="collinear"):
        validate_points(line, "line")
    bent = line.copy()
    bent[500] += [0.0, 0.0, 1e-6]  # one point a micrometre off the line: a valid (thin) cloud
    validate_points(bent, "bent")


def test_unknown_units_are_a_config_error():
    with pytest.raises(ConfigError, match="units"):
        load_geometry(DATA / "modelnet_quirk_cube.off", units="inch")


def test_single_object_class_in_cross_validation():
    """make_folds (Weka stratification, the default) deals a one-object class into one test fold;
    run_model then scores that object as a miss (its class is absent from the training folds)
    and keeps the class in the confusion matrix. sklearn stratification refuses, naming the class."""
    from cloudsig.learning.model_selection.evaluation import make_folds, run_model

    rng = np.random.default_rng(0)
    labels = ["a"] * 6 + ["b"] * 6 + ["lonely"]
    frame = pd.DataFrame(
        {
            "object_id": [f"o{i}" for i in range(len(labels))],
            "label": labels,
            "split": "all",
            "size_class": pd.Categorical(["small"] * len(labels), categories=["very_small", "small", "medium", "large", "very_large"], ordered=True),
            "symmetry": rng.random(len(labels)),
            "x": [0.0] * 6 + [1.0] * 6 + [2.0],
        }
    )
    folds = make_folds(labels, 3, seed=1)
    lonely = labels.index("lonely")
    assert sum(lonely in test for _, test in folds[0]) == 1
    metrics, predictions = run_model(frame, "tree", None, {"folds": 3, "seed": 1})
    assert len(predictions) == len(labels)
    row = predictions[predictions["object_id"] == f"o{lonely}"].iloc[0]
    assert row["predicted"] != "lonely"
    assert metrics["per_class"]["lonely"]["support"] == 1
    assert metrics["per_class"]["lonely"]["recall"] == 0.0
    assert np.isfinite(metrics["accuracy"]) and np.isfinite(metrics["weighted_roc_auc"])
    with pytest.raises(ValueError, match="class 'lonely' has only 1 objects"):
        make_folds(labels, 3, seed=1, stratification="sklearn")
    with pytest.raises(ValueError, match="class 'lonely' has a single object"):
        make_folds(labels, 3, seed=1, stratification="sklearn", min_class_policy="reduce")


@pytest.mark.slow
def test_five_million_point_cloud_within_memory(tmp_path):
    """A 5 000 000-point cloud goes through load → cloud → features in one process; its peak
    resident memory stays under 2 GB (measured in a child process)."""
    path = tmp_path / "big.npy"
    generate = (
        "import sys, numpy as np\n"
        "from cloudsig.data.generator import generate_object\n"
        "from cloudsig.data.sampling import sample_surface\n"
        "np.save(sys.argv[1], sample_surface(generate_object('chair', 3), 5_000_000, np.random.default_rng(1)))\n"
    )
    subprocess.run([sys.executable, "-c", generate, str(path)], check=True, timeout=300)
    assert path.stat().st_size > 5_000_000 * 24
    script = tmp_path / "big.py"
    script.write_text(
        textwrap.dedent(
            f"""\
            import copy, json, resource
            import yaml
            from cloudsig.data.clouds import make_cloud
            from cloudsig.features.extraction import VECTORS, extract_features, failed_fits
            config = yaml.safe_load(open({str(Path(__file__).resolve().parents[1] / "config.yaml")!r}))
            params = {{k: copy.deepcopy(config[k]) for k in ("normalization", "size_classes", "descriptors", "fits", "symmetry")}}
            points = make_cloud({{"path": {str(path)!r}, "source": "cloud", "seed": 3}}, config["cloud"], "m")
            features = extract_features(points, params, 3)
            print(json.dumps({{"n_points": features["n_points"],
                               "failed": [failed_fits(features, v) for v in VECTORS],
                               "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}}))
            """
        )
    )
    result = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stderr[-3000:]
    report = json.loads(result.stdout.strip().splitlines()[-1])
    assert report["n_points"] == 5_000_000
    assert report["failed"] == [[], []]
    assert report["peak_mb"] < 2000, f"peak RSS {report['peak_mb']:.0f} MB"


# --------------------------------------------------------------------------------------------
# through the workflow
# --------------------------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("case", list(BAD))
def test_fail_mode_stops_at_the_manifest_naming_the_file(repo_root, tmp_path, case):
    relative, writer, _, reason = BAD[case]
    root = make_dataset(tmp_path / "data", {"wine_glass": (11,)})
    path = _place(root, relative, writer)
    workdir = copy_workflow(tmp_path / "work")
    overlay = write_overlay(workdir, root, "fail")
    result = snakemake(workdir, ["results/dataset/manifest.tsv"], overlay)
    output = result.stdout + result.stderr
    assert result.returncode != 0
    line = f"cloudsig error in rule manifest: {printable(path)}: "
    matching = [text for text in output.splitlines() if text.startswith(line)]
    assert matching, output[-3000:]
    assert re.search(reason, matching[0][len(line):]), matching[0]
    assert "Traceback" not in output
    results = workdir / "results"
    assert not (results / "dataset/manifest.tsv").exists()
    assert not (results / "dataset/excluded.tsv").exists()
    assert temp_files(results) == []


@pytest.fixture(scope="module")
def skip_run(repo_root, tmp_path_factory):
    """One skip-mode run over a dataset holding every bad and every odd-but-usable file."""
    base = tmp_path_factory.mktemp("robust_skip")
    root = make_dataset(base / "data")
    paths = {case: _place(root, rel, writer) for case, (rel, writer, *_rest) in {**BAD, **USABLE}.items()}
    workdir = copy_workflow(base / "work")
    overlay = write_overlay(workdir, root, "skip")
    targets = [
        "results/dataset/excluded.tsv",
        "results/matrices/fourier_polynomial.parquet",
        "results/matrices/gaussian_sinusoid_polynomial.parquet",
        "results/learning/runs/fourier_polynomial/tree.json",
    ]
    result = snakemake(workdir, targets, overlay)
    return workdir, paths, result


@pytest.mark.slow
def test_skip_mode_finishes_and_lists_every_bad_file(skip_run):
    workdir, paths, result = skip_run
    assert result.returncode == 0, (result.stdout + result.stderr)[-4000:]
    excluded = pd.read_csv(workdir / "results/dataset/excluded.tsv", sep="\t", keep_default_na=False)
    assert len(excluded) == len(BAD)
    for case, (_, _, object_id, reason) in BAD.items():
        rows = excluded[excluded["path"] == printable(paths[case])]
        assert len(rows) == 1, case
        assert rows.iloc[0]["object_id"].startswith(object_id), case
        assert re.search(reason, rows.iloc[0]["reason"]), (case, rows.iloc[0]["reason"])
    manifest = pd.read_csv(workdir / "results/dataset/manifest.tsv", sep="\t")
    assert set(manifest["object_id"]).isdisjoint(excluded["object_id"])
    assert temp_files(workdir / "results") == []


@pytest.mark.slow
def test_skip_mode_matrices_hold_the_usable_files_and_no_nan(skip_run):
    workdir, paths, result = skip_run
    assert result.returncode == 0
    expected = {f"{c}__{c}_{s}" for c, seeds in GOOD.items() for s in seeds} | {oid for _, _, oid in USABLE.values()}
    for vector in ("fourier_polynomial", "gaussian_sinusoid_polynomial"):
        frame = pd.read_parquet(workdir / f"results/matrices/{vector}.parquet")
        assert set(frame["object_id"]) == expected
        assert not frame.isna().any(axis=None)
        assert "nan" not in (workdir / f"results/matrices/{vector}.arff").read_text().lower().split("@data")[1]
        # every other listed object is in the matrix's excluded list, with the manifest's reason
        # (a file whose name is not UTF-8, a FIFO and a device are not listed for the per-object
        # jobs at all: no job is planned that would open them)
        dataset = pd.read_csv(workdir / "results/dataset/excluded.tsv", sep="\t", keep_default_na=False)
        matrix = pd.read_csv(workdir / f"results/matrices/{vector}.excluded.tsv", sep="\t", keep_default_na=False)
        listed = dataset[~dataset["reason"].str.contains("not valid UTF-8|not a regular file")]
        assert dict(zip(matrix["object_id"], matrix["reason"])) == dict(zip(listed["object_id"], listed["reason"]))
        assert len(listed) == len(BAD) - 3
    # the one-object class goes through cross-validation as documented (a miss, no error)
    metrics = json.loads((workdir / "results/learning/runs/fourier_polynomial/tree.json").read_text())
    assert metrics["per_class"]["cube"]["support"] == 1
    assert metrics["n_objects"] == len(expected)


@pytest.mark.slow
def test_one_feature_json_of_a_folder_dataset_can_be_a_target(skip_run):
    """After the manifest checkpoint ran, a per-object target resolves (the features rule reads
    the manifest row, so the manifest is its input); used to run a large dataset in chunks."""
    workdir, _, result = skip_run
    assert result.returncode == 0
    target = sorted((workdir / "results/features").glob("*.json"))[0]
    target.unlink()
    overlay = workdir / "tests/configs/robustness.yaml"  # written by the skip_run fixture
    rerun = snakemake(workdir, [str(target.relative_to(workdir))], overlay)
    assert rerun.returncode == 0, (rerun.stdout + rerun.stderr)[-4000:]
    assert json.loads(target.read_text())["object_id"] == target.stem


# --------------------------------------------------------------------------------------------
# configuration errors stop Snakemake at parse time, naming the key (tests/test_config.py checks
# the same classes at library level, and unknown units through Snakemake; here the other classes
# through Snakemake, one run each)
# --------------------------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize(
    ("overlay", "says"),
    [
        ("cloud:\n  n_pointz: 100\n", "config key 'cloud.n_pointz': unknown key"),
        ("cloud:\n  n_points: lots\n", "config key 'cloud.n_points': 'lots' is not of type 'integer'"),
        ("descriptors:\n  V1: {sampling_rate: 0.5, bins: 100000}\n", "config key 'descriptors.V1.bins': 100000 is greater than the maximum of 4096"),
        ("dataset:\n  kind: folder\n  root: /no/such/dataset\n", "config key 'dataset.root': folder '/no/such/dataset' does not exist"),
    ],
    ids=["unknown key", "wrong type", "out of range", "missing path"],
)
def test_config_errors_stop_snakemake_before_any_job(repo_root, tmp_path, overlay, says):
    workdir = copy_workflow(tmp_path / "work")
    (workdir / "bad.yaml").write_text(overlay)
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", "-j2", "--configfile", SMALL, "bad.yaml"],
        cwd=workdir, capture_output=True, text=True, timeout=300,
    )
    output = result.stdout + result.stderr
    assert result.returncode != 0
    assert says in output, output[-2000:]
    assert "Building DAG of jobs" not in output and not (workdir / "results").exists()


# --------------------------------------------------------------------------------------------
# a bad object inside a batch: it passes the manifest's checks (a valid cloud file) but its
# features cannot be computed; its batch-mates are computed in the same job
# --------------------------------------------------------------------------------------------


def _nearly_identical(path: Path) -> None:
    """497 copies of one point and 3 others: a valid cloud, but no valid angle triple."""
    _xyz(path, np.r_[np.zeros((497, 3)), np.eye(3) * 1e-3])


MATES = {"wine_glass": (11, 12), "mug": (21,)}
BAD_IN_BATCH = "mug__nearly_identical"


def batch_run(tmp_path: Path, on_bad_object: str) -> tuple[Path, subprocess.CompletedProcess]:
    root = make_dataset(tmp_path / "data", MATES)
    _place(root, b"mug/nearly_identical.xyz", _nearly_identical)
    workdir = copy_workflow(tmp_path / "work")
    overlay = write_overlay(workdir, root, on_bad_object)
    with overlay.open("a") as handle:
        handle.write("execution: {objects_per_job: 50}\n")  # the four objects make one batch
    return workdir, snakemake(workdir, ["results/matrices/fourier_polynomial.parquet"], overlay)


def mates(workdir: Path) -> list[str]:
    return sorted(p.stem for p in (workdir / "results/clouds").glob("*.ply") if p.stem != BAD_IN_BATCH)


@pytest.mark.slow
def test_skip_mode_excludes_a_bad_object_inside_its_batch(tmp_path):
    workdir, result = batch_run(tmp_path, "skip")
    assert result.returncode == 0, (result.stdout + result.stderr)[-4000:]
    document = json.loads((workdir / f"results/features/{BAD_IN_BATCH}.json").read_text())
    assert re.search(r"no valid sample", document["excluded"]) and "features" not in document
    frame = pd.read_parquet(workdir / "results/matrices/fourier_polynomial.parquet")
    assert sorted(frame["object_id"]) == mates(workdir) and len(mates(workdir)) == 3
    excluded = pd.read_csv(workdir / "results/matrices/fourier_polynomial.excluded.tsv", sep="\t")
    assert list(excluded["object_id"]) == [BAD_IN_BATCH]
    assert temp_files(workdir / "results") == []


@pytest.mark.slow
def test_fail_mode_names_the_bad_object_and_keeps_its_batch_mates_work(tmp_path):
    workdir, result = batch_run(tmp_path, "fail")
    output = result.stdout + result.stderr
    assert result.returncode != 0
    lines = [line for line in output.splitlines() if line.startswith("cloudsig error in rule features_b_")]
    assert len(lines) == 1, output[-3000:]
    assert f"1 bad object(s): {BAD_IN_BATCH}: {BAD_IN_BATCH} (results/clouds/{BAD_IN_BATCH}.ply)" in lines[0]
    assert re.search(r"no valid sample", lines[0]) and "Traceback" not in output
    # the failed job's outputs are gone (no partial batch) ...
    assert not (workdir / "results/features").exists() or not list((workdir / "results/features").glob("*.json"))
    assert temp_files(workdir / "results") == []
    # ... but every batch-mate's descriptors were computed and cached: a re-run reuses them
    for object_id in mates(workdir):
        assert len(list((workdir / "results/cache/descriptors" / object_id).glob("*.json"))) == 10, object_id


@pytest.mark.slow
def test_an_added_file_runs_only_its_own_batch_and_reaches_the_matrix(tmp_path):
    """Batches are planned from the folder listing: a new file must get its batch run (its
    index has a new name, so the matrix asks for it) while the other batches are kept."""
    root = make_dataset(tmp_path / "data", {"wine_glass": (11, 12), "mug": (21,)})
    workdir = copy_workflow(tmp_path / "work")
    overlay = write_overlay(workdir, root, "skip")
    with overlay.open("a") as handle:
        handle.write("execution: {objects_per_job: 1}\n")  # one object a batch
    target = ["results/matrices/fourier_polynomial.parquet"]
    assert snakemake(workdir, target, overlay).returncode == 0
    before = {p.name: p.stat().st_mtime_ns for p in (workdir / "results/features").glob("*.json")}
    _place(root, b"mug/mug_22.ply", lambda p: write_ply_mesh(p, generate_object("mug", 22)))
    rerun = snakemake(workdir, target, overlay)
    assert rerun.returncode == 0, (rerun.stdout + rerun.stderr)[-3000:]
    frame = pd.read_parquet(workdir / target[0])
    assert "mug__mug_22" in set(frame["object_id"]) and len(frame) == 4
    after = {p.name: p.stat().st_mtime_ns for p in (workdir / "results/features").glob("*.json")}
    assert {name for name in before if after[name] != before[name]} == set()
