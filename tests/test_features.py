"""The per-object pipeline (Figure 4.1), its descriptor cache and the feature matrices."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from cloudsig.errors import CloudsigError
from cloudsig.features.distributions import DESCRIPTORS
from cloudsig.features.extraction import CURVE_MODELS, VECTORS, extract_features
from cloudsig.features.matrices import attribute_names, build_matrix, write_arff, write_parquet


def test_curve_models_follow_the_dissertation():
    # Gaussian for distance, area, volume; Sinusoid for angle and torsion; Fourier for all (4.3.5).
    assert {d for d, m in CURVE_MODELS.items() if m[0] == "sin"} == {"A1", "A2", "T1", "T2"}
    assert {d for d, m in CURVE_MODELS.items() if m[0] == "gauss"} == {"D1", "D2", "Ar1", "Ar2", "V1", "V2"}
    assert all(m[1] == "fourier" for m in CURVE_MODELS.values())


def test_document_contents(chair_points, feature_params):
    doc = extract_features(chair_points, feature_params, object_seed=11)
    assert doc["size_class"] in ("small", "medium", "large")
    assert 0.0 <= doc["symmetry"] <= 13.0
    assert np.allclose(doc["bounding_box_mm"], np.ptp(chair_points, axis=0) * 1000)
    for name in DESCRIPTORS:
        entry = doc["descriptors"][name]
        assert np.isclose(sum(entry["histogram"]["probabilities"]), 1.0)
        assert len(entry["histogram"]["edges"]) == 33
        assert set(entry["fits"]) == set(CURVE_MODELS[name])
        for fit in entry["fits"].values():
            assert fit["status"] in ("ok", "not_converged")
            assert fit["r2"] is not None and fit["r2"] > 0.5
    assert len(doc["poly_surface"]["coefficients"]) == 21


def test_same_seed_same_features_and_seed_matters(chair_points, feature_params):
    a = extract_features(chair_points, feature_params, object_seed=3)
    b = extract_features(chair_points, feature_params, object_seed=3)
    c = extract_features(chair_points, feature_params, object_seed=4)
    hist = lambda d: d["descriptors"]["D1"]["histogram"]["probabilities"]  # noqa: E731
    assert hist(a) == hist(b)
    assert hist(a) != hist(c)


def test_partial_recompute_touches_only_the_changed_descriptor(tmp_path, chair_points, feature_params):
    full = extract_features(chair_points, feature_params, object_seed=5, cache_dir=tmp_path)
    assert all(full["descriptors"][d]["computed"] for d in DESCRIPTORS)
    cached = {p.name: p.stat().st_mtime_ns for p in tmp_path.iterdir()}

    changed = copy.deepcopy(feature_params)
    changed["descriptors"]["A2"]["bins"] = 48
    partial = extract_features(chair_points, changed, object_seed=5, cache_dir=tmp_path)
    recomputed = {d for d in DESCRIPTORS if partial["descriptors"][d]["computed"]}
    assert recomputed == {"A2"}
    for name, mtime in cached.items():  # no cached descriptor was rewritten
        assert (tmp_path / name).stat().st_mtime_ns == mtime
    # The recomputed descriptor equals what a full run with the new parameters gives.
    fresh = extract_features(chair_points, changed, object_seed=5)
    assert partial["descriptors"]["A2"]["histogram"] == fresh["descriptors"]["A2"]["histogram"]
    assert partial["descriptors"]["A2"]["fits"] == fresh["descriptors"]["A2"]["fits"]
    assert partial["descriptors"]["D1"]["fits"] == full["descriptors"]["D1"]["fits"]


def _documents(points, params, n=3):
    rng = np.random.default_rng(0)
    docs = []
    for i in range(n):
        moved = points * rng.uniform(0.5, 2.0) + rng.normal(size=3)
        docs.append({"object_id": f"chair_{i:03d}", "label": "chair", "split": "all",
                     "features": extract_features(moved, params, object_seed=i)})
    return docs


@pytest.mark.parametrize(("vector", "n_attributes"), [("fourier_polynomial", 203), ("gaussian_sinusoid_polynomial", 263)])
def test_matrix_layout(tmp_path, chair_points, feature_params, vector, n_attributes):
    docs = _documents(chair_points, feature_params)
    frame, excluded = build_matrix(docs, vector)
    assert excluded == []
    assert frame.shape == (3, 3 + n_attributes)  # object_id, label, split + attributes (Table 4.3)
    names = attribute_names(docs[0]["features"], vector)
    assert names[:2] == ["size_class", "symmetry"]
    assert names[-21:][0] == "poly.p00" and names[-1] == "poly.p05"
    if vector == "fourier_polynomial":
        assert "D2.fourier.a3" in names and "V2.fourier.w" in names
    else:
        assert "A1.sin.b2" in names and "D1.gauss.c8" in names and "Ar2.gauss.a1" in names
    assert not frame.drop(columns=["size_class", "object_id", "label", "split"]).isna().any(axis=None)
    write_parquet(frame, tmp_path / "m.parquet", {"seed": 1})
    write_arff(frame, tmp_path / "m.arff", relation=vector)
    text = (tmp_path / "m.arff").read_text()
    assert "@ATTRIBUTE size_class {very_small,small,medium,large,very_large}" in text
    assert text.count("@ATTRIBUTE") == n_attributes + 1 and "STRING" not in text  # attributes + class


def test_failed_fit_is_an_error_or_an_exclusion(chair_points, feature_params):
    docs = _documents(chair_points, feature_params, n=2)
    fit = docs[1]["features"]["descriptors"]["T1"]["fits"]["sin"]
    fit["status"], fit["coefficients"] = "failed", [None] * len(fit["coefficients"])
    with pytest.raises(CloudsigError, match="chair_001.*T1.sin"):
        build_matrix(docs, "gaussian_sinusoid_polynomial", on_bad_object="fail")
    frame, excluded = build_matrix(docs, "gaussian_sinusoid_polynomial", on_bad_object="skip")
    assert list(frame["object_id"]) == ["chair_000"] and excluded[0][0] == "chair_001"
    frame, _ = build_matrix(docs, "fourier_polynomial")  # the other vector does not use sin fits
    assert len(frame) == 2


def test_vectors_cover_all_descriptors():
    for mapping in VECTORS.values():
        assert tuple(mapping) == DESCRIPTORS


def test_a_feature_document_that_is_not_json_is_a_clear_error(tmp_path):
    from cloudsig.errors import BadInputError
    from cloudsig.features.extraction import read_feature_document

    good = tmp_path / "good.json"
    good.write_text('{"object_id": "a", "excluded": "empty file"}')
    assert read_feature_document(good)["excluded"] == "empty file"
    for name, text in (("truncated.json", '{"object_id": '), ("list.json", "[1, 2]")):
        (tmp_path / name).write_text(text)
        with pytest.raises(BadInputError, match=name):
            read_feature_document(tmp_path / name)


def test_a_truncated_or_hand_edited_cache_entry_is_recomputed_not_trusted(tmp_path, chair_points, feature_params):
    import json

    first = extract_features(chair_points, feature_params, object_seed=6, cache_dir=tmp_path)
    by_descriptor = {p.name.split("-")[0]: p for p in tmp_path.iterdir()}
    truncated, edited = by_descriptor["D2"], by_descriptor["T1"]
    truncated.write_text(truncated.read_text()[:200])
    record = json.loads(edited.read_text())
    record["entry"]["fits"]["fourier"]["coefficients"][0] += 1.0  # plausible, wrong
    edited.write_text(json.dumps(record))
    again = extract_features(chair_points, feature_params, object_seed=6, cache_dir=tmp_path)
    assert {d for d in DESCRIPTORS if again["descriptors"][d]["computed"]} == {"D2", "T1"}
    for d in DESCRIPTORS:
        assert again["descriptors"][d]["fits"] == first["descriptors"][d]["fits"]
    third = extract_features(chair_points, feature_params, object_seed=6, cache_dir=tmp_path)
    assert not any(third["descriptors"][d]["computed"] for d in DESCRIPTORS)  # rewritten, trusted again


def test_the_arff_holds_the_learners_attributes_and_keeps_the_ids_in_comments(tmp_path, chair_points, feature_params):
    """scipy's ARFF reader (which refuses STRING attributes, like Weka's classifiers) reads it;
    the object ids come back from the row comments, in the Parquet matrix's order."""
    from scipy.io import arff

    from cloudsig.features.matrices import read_arff_ids, write_split_arffs

    docs = _documents(chair_points, feature_params, n=4)
    for doc, split in zip(docs, ("train", "test", "train", "test")):
        doc["split"] = split
    docs[1]["label"] = "mug"
    frame, _ = build_matrix(docs, "fourier_polynomial")
    write_arff(frame, tmp_path / "m.arff", relation="fourier_polynomial", comment="provenance\nline two")
    data, meta = arff.loadarff(tmp_path / "m.arff")
    assert meta.names() == [c for c in frame.columns if c not in ("object_id", "label", "split")] + ["class"]
    assert len(data) == len(frame)
    assert np.allclose(data["symmetry"], frame["symmetry"]) and np.allclose(data["V2.fourier.w"], frame["V2.fourier.w"])
    assert read_arff_ids(tmp_path / "m.arff") == list(zip(frame["object_id"], frame["split"]))
    write_split_arffs(frame, tmp_path / "train.arff", tmp_path / "test.arff", "fourier_polynomial")
    train, train_meta = arff.loadarff(tmp_path / "train.arff")
    test, test_meta = arff.loadarff(tmp_path / "test.arff")
    assert len(train) == len(test) == 2
    assert train_meta["class"][1] == test_meta["class"][1] == ("chair", "mug")  # same classes declared
    assert [s for _, s in read_arff_ids(tmp_path / "test.arff")] == ["test", "test"]
    with pytest.raises(CloudsigError, match="no 'train' rows"):
        write_split_arffs(frame[frame["split"] == "test"], tmp_path / "a.arff", tmp_path / "b.arff", "x")
