"""``cloudsig predict``: safe model loading and per-file errors.

Model safety (fast): the command refuses, with one clear line and exit code 2, every model file
that is not one of cloudsig's own (a pickle, a random zip, a skops file of a plain scikit-learn
model, a cloudsig model with tampered metadata, a forged file whose checksum is right but which
would construct a foreign type), and loading never executes code from the file.

Prediction (slow, on the small workflow run's Fourier-Polynomial matrix): bad input files each
get their own error line while the good files of the same call are classified (exit code 1),
and a default-dataset object is classified correctly by a model trained on the other objects.
"""

from __future__ import annotations

import json
import os
import pickle
import re
import shutil
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from workflow_copy import copy_workflow

from cloudsig.errors import CloudsigError
from cloudsig.features.extraction import feature_params
from cloudsig.learning.models import attribute_columns, build_model, encode_features
from cloudsig.learning.persistence import METADATA_ENTRY, save_model

SMALL = "tests/configs/small.yaml"
VECTOR = "fourier_polynomial"


def predict(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "cloudsig.cli", "predict", *args]
    return subprocess.run(
        [os.fsencode(a) for a in command], capture_output=True, timeout=600, env=env
    )


def text(stream: bytes) -> str:
    return stream.decode("utf-8", errors="backslashreplace")


# --------------------------------------------------------------------------------------------
# model files that are not cloudsig's own
# --------------------------------------------------------------------------------------------


def _small_frame() -> pd.DataFrame:
    rng = np.random.default_rng(0)
    labels = np.repeat(["a", "b", "c"], 6)
    return pd.DataFrame(
        {
            "object_id": [f"o{i}" for i in range(len(labels))],
            "label": labels,
            "split": "all",
            "size_class": pd.Categorical(["small"] * len(labels), categories=["very_small", "small", "medium", "large", "very_large"], ordered=True),
            "symmetry": rng.random(len(labels)),
            "D1.fourier.a0": rng.random(len(labels)) + np.repeat([0.0, 1.0, 2.0], 6),
        }
    )


class _Armed:
    """Unpickling this creates ``marker`` (what a malicious pickle would do, harmlessly)."""

    def __init__(self, marker: str) -> None:
        self.marker = marker

    def __reduce__(self):
        return (open, (self.marker, "w"))


@pytest.fixture()
def foreign_models(tmp_path) -> dict[str, tuple[Path, str]]:
    """name -> (model file, what the refusal must say)."""
    frame = _small_frame()
    columns = attribute_columns(frame)
    X, y = encode_features(frame, columns), frame["label"].to_numpy()
    tree = build_model("tree", None, len(columns), 3, 1).fit(X, y)
    files: dict[str, tuple[Path, str]] = {}

    armed = tmp_path / "armed.skops"
    armed.write_bytes(pickle.dumps(_Armed(str(tmp_path / "pickle_ran"))))
    files["pickle with a payload"] = (armed, "not a cloudsig model file (not a skops zip archive")

    plain_pickle = tmp_path / "model.pkl"
    plain_pickle.write_bytes(pickle.dumps(tree))
    files["pickled estimator"] = (plain_pickle, "pickles are never loaded")

    random_zip = tmp_path / "random.skops"
    with zipfile.ZipFile(random_zip, "w") as archive:
        archive.writestr("schema.json", "{}")
        archive.writestr("notes.txt", "hello")
    files["random zip"] = (random_zip, "no cloudsig metadata")

    import skops.io as sio

    plain = tmp_path / "plain_sklearn.skops"
    sio.dump(tree, plain)
    files["skops file of a plain sklearn model"] = (plain, "no cloudsig metadata")

    good = tmp_path / "good.skops"
    save_model(good, tree, {"vector": VECTOR, "columns": columns, "classes": ["a", "b", "c"]})
    tampered = tmp_path / "tampered.skops"
    with zipfile.ZipFile(good) as src, zipfile.ZipFile(tampered, "w") as dst:
        for info in src.infolist():
            data = src.read(info.filename)
            if info.filename == METADATA_ENTRY:
                envelope = json.loads(data)
                envelope["metadata"]["classes"] = ["x", "y", "z"]
                data = json.dumps(envelope).encode()
            dst.writestr(info, data)
    files["tampered metadata"] = (tampered, "checksum mismatch")

    not_a_file = tmp_path / "missing.skops"
    files["missing file"] = (not_a_file, "no such model file")
    return files


def test_armed_pickle_really_is_armed(tmp_path):
    """Sanity check of the fixture: unpickling the payload does create its marker."""
    marker = tmp_path / "ran"
    subprocess.run([sys.executable, "-c", "import pickle, sys; pickle.loads(open(sys.argv[1], 'rb').read())",
                    str(_write(tmp_path / "p.pkl", pickle.dumps(_Armed(str(marker)))))], check=True)
    assert marker.exists()


def _write(path: Path, data: bytes) -> Path:
    path.write_bytes(data)
    return path


@pytest.mark.parametrize(
    "name",
    ["pickle with a payload", "pickled estimator", "random zip", "skops file of a plain sklearn model",
     "tampered metadata", "missing file"],
)
def test_predict_refuses_foreign_model_files(foreign_models, tmp_path, name):
    model, says = foreign_models[name]
    result = predict(str(model), str(Path(__file__).parent / "data/modelnet_quirk_cube.off"))
    stderr = text(result.stderr)
    assert result.returncode == 2, stderr
    assert stderr.startswith(f"cloudsig predict: {model}: ") and says in stderr, stderr
    assert len(stderr.strip().splitlines()) == 1 and "Traceback" not in stderr
    assert result.stdout == b""
    assert not (tmp_path / "pickle_ran").exists()


def test_forged_model_with_a_foreign_type_is_refused_before_construction(tmp_path):
    """A forger can recompute the (unsigned) checksum; the type allow-list still refuses the file
    before skops constructs anything, so the foreign class's code never runs."""
    from cloudsig.learning import persistence

    package = tmp_path / "pkg"
    package.mkdir()
    (package / "evil_model.py").write_text(
        textwrap.dedent(
            f"""\
            import numpy as np

            class Evil:
                classes_ = np.array(["a"])

                def __setstate__(self, state):
                    open({str(tmp_path / "setstate_ran")!r}, "w").close()
                    self.__dict__.update(state)

                def predict_proba(self, X):
                    return np.ones((len(X), 1))
            """
        )
    )
    sys.path.insert(0, str(package))
    try:
        import evil_model

        forged = tmp_path / "forged.skops"
        save_model(forged, evil_model.Evil(), {"vector": VECTOR, "columns": [], "classes": ["a"]})
    finally:
        sys.path.remove(str(package))
        sys.modules.pop("evil_model", None)
    with zipfile.ZipFile(forged) as archive:  # the checksum is valid: a forger can compute it
        envelope = json.loads(archive.read(METADATA_ENTRY))
        assert envelope["payload_sha256"] == persistence._payload_digest(archive)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(package), os.environ.get("PYTHONPATH", "")])}
    result = predict(str(forged), str(Path(__file__).parent / "data/modelnet_quirk_cube.off"), env=env)
    stderr = text(result.stderr)
    assert result.returncode == 2, stderr
    assert "refusing to load types outside cloudsig's allow-list: ['evil_model.Evil']" in stderr
    assert not (tmp_path / "setstate_ran").exists()


@pytest.mark.parametrize("package, wrote", [("cloudsig", "0.0.9"), ("scikit-learn", "1.2.2")])
def test_a_model_from_another_release_is_refused_naming_both_versions(tmp_path, monkeypatch, package, wrote):
    """The stated rule: same cloudsig and scikit-learn release (major.minor) or no prediction;
    a patch release is accepted."""
    from sklearn.tree import DecisionTreeClassifier

    from cloudsig.learning import persistence

    installed = persistence._versions()
    tree = DecisionTreeClassifier().fit([[0.0], [1.0]], ["a", "b"])
    for version, accepted in ((wrote, False), (".".join([*installed[package].split(".")[:2], "99"]), True)):
        monkeypatch.setattr(persistence, "_versions", lambda v=version: {**installed, package: v})
        path = tmp_path / f"model-{version}.skops"
        save_model(path, tree, {"vector": VECTOR, "columns": ["x"], "classes": ["a", "b"]})
        monkeypatch.setattr(persistence, "_versions", lambda: installed)
        if accepted:
            persistence.load_model(path)
            continue
        with pytest.raises(CloudsigError) as info:
            persistence.load_model(path)
        message = str(info.value)
        assert f"model written with {package} {wrote}, this is {package} {installed[package]}" in message
        assert str(path) in message and "retrain" in message
        assert persistence.read_metadata(path)["vector"] == VECTOR  # still readable, for inspection


# --------------------------------------------------------------------------------------------
# predictions from a model trained on the small workflow run
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def small_run(repo_root, tmp_path_factory) -> Path:
    """The small configuration run up to the Fourier-Polynomial matrix (meshes, clouds, features)."""
    target = tmp_path_factory.mktemp("predict") / "run"
    target.mkdir()
    copy_workflow(target)
    command = [sys.executable, "-m", "snakemake", "-j2", f"results/matrices/{VECTOR}.parquet", "--configfile", SMALL]
    result = subprocess.run(command, cwd=target, capture_output=True, text=True, timeout=1200)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    return target


def train(run: Path, out: Path, model: str = "forest", leave_out: str | None = None) -> Path:
    """A cloudsig model file trained by cloudsig.learning.study.train_final_model on the run's matrix
    (optionally without one object), with the run's own pipeline parameters."""
    import yaml

    from cloudsig.learning.study import train_final_model

    config = yaml.safe_load((run / "config.yaml").read_text())
    small = yaml.safe_load((run / SMALL).read_text())
    for key, value in small.items():  # Snakemake's merge of the overlay (two levels suffice here)
        config[key] = {**config[key], **value} if isinstance(value, dict) else value
    frame = pd.read_parquet(run / f"results/matrices/{VECTOR}.parquet")
    if leave_out is not None:
        assert leave_out in set(frame["object_id"])
        frame = frame[frame["object_id"] != leave_out].reset_index(drop=True)
    matrix = out.with_suffix(".parquet")
    frame.to_parquet(matrix, index=False)
    best = out.with_suffix(".best.json")
    best.write_text(json.dumps({"best": {VECTOR: {"model": model}}}))
    pipeline = {
        "features": feature_params(config),
        "cloud": config["cloud"],
        "units": config["dataset"]["units"],
    }
    train_final_model(matrix, best, VECTOR, config["learning"]["hyperparameters"], config["seed"], pipeline, out)
    return out


@pytest.mark.slow
def test_bad_files_get_their_own_error_and_good_files_still_predict(small_run, tmp_path):
    import test_robustness as bad

    model = train(small_run, tmp_path / "model.skops")
    files: list[Path] = []
    expected_errors: dict[str, str] = {}
    for case, (relative, writer, _, reason) in bad.BAD.items():
        if case == "non-UTF-8 file name":
            continue  # a name, not content: predict reads it fine (below, among the good files)
        path = bad._place(tmp_path / "inputs", relative, writer)
        files.append(path)
        expected_errors[str(path)] = reason
    good = [
        small_run / "results/dataset/meshes/mug_001.ply",
        bad._place(tmp_path / "inputs", b"odd/caf\xe9.ply", lambda p: shutil.copy(small_run / "results/dataset/meshes/clip_002.ply", p)),
        bad._place(tmp_path / "inputs", b"odd/modelnet_quirk_cube.off", lambda p: shutil.copy(bad.DATA / "modelnet_quirk_cube.off", p)),
    ]
    ordered = [good[0], *files[:4], good[1], *files[4:], good[2]]
    strict_stdout = {**os.environ, "PYTHONIOENCODING": "utf-8"}  # a terminal that refuses surrogates
    result = predict(str(model), *[str(p) for p in ordered], env=strict_stdout)
    stdout, stderr = text(result.stdout), text(result.stderr)
    assert result.returncode == 1, stdout + stderr
    assert "Traceback" not in stderr
    errors = [line for line in stderr.splitlines() if line.startswith("error: ")]
    assert len(errors) == len(files), stderr
    for path, reason in expected_errors.items():
        mine = [line for line in errors if line.startswith(f"error: {bad.printable(Path(path))}: ")]
        assert len(mine) == 1, (path, stderr)
        assert re.search(reason, mine[0]), mine[0]
    predictions = [line for line in stdout.splitlines() if line.strip()]
    assert len(predictions) == len(good), stdout
    for path, line in zip(good, predictions):
        assert line.startswith(f"{bad.printable(path)}: "), line


@pytest.mark.slow
@pytest.mark.parametrize("object_id", ["wine_glass_003", "clip_003"])
def test_leave_one_out_object_is_recognized(small_run, tmp_path, object_id):
    """Train the J48 tree on the small run's matrix without one object; ``cloudsig predict`` on
    that object's mesh returns its class (easy classes; objects the generator made as CAD meshes,
    the way predict samples every mesh).

    Not every object passes: predict samples the mesh with its own seed (from the file name), and
    several Fourier fits jump between coefficients ~1 and ~1e3 from one sample to the next, so
    over the 18 CAD objects of the small run this leave-one-out succeeds for 10 with the tree
    (wine_glass_002 and clip_002 fail) -- see docs/robustness.md."""
    manifest = pd.read_csv(small_run / "results/dataset/manifest.tsv", sep="\t").set_index("object_id")
    assert manifest.loc[object_id, "source"] == "cad"
    model = train(small_run, tmp_path / "loo.skops", model="tree", leave_out=object_id)
    mesh = small_run / manifest.loc[object_id, "path"]
    result = predict(str(model), str(mesh), "--json")
    assert result.returncode == 0, text(result.stderr)
    (answer,) = json.loads(result.stdout)
    assert answer["ok"], answer
    assert answer["predicted"] == manifest.loc[object_id, "class"], answer["top"]
