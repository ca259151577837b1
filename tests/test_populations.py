"""The ablation's population settings as recognizer candidates: descriptors re-computed at
another population and bin count, vectors marked with that setting, the candidates they add,
the workflow job that computes them and the prediction of a new file from them."""

import json

import numpy as np
import pytest

from cloudsig.catalog.descriptors import at_setting, parse_setting, setting_name, vector_label, vector_parts, vector_settings
from cloudsig.errors import CloudsigError
from cloudsig.features.extraction import extract_features
from cloudsig.features.matrices import build_matrix, vector_attributes
from cloudsig.features.populations import (
    at_population,
    attach_population,
    descriptors_at_population,
    merged_populations,
    uniform_setting,
    with_population,
)
from cloudsig.recognizer.training import candidate_vectors, population_settings

from test_predict import without_timings


def numbers(descriptor):
    """A descriptor entry's histogram and fits (not its cache bookkeeping)."""
    return without_timings({"histogram": descriptor["histogram"], "fits": descriptor["fits"]})


@pytest.fixture()
def cloud():
    rng = np.random.default_rng(3)
    points = rng.normal(size=(600, 3)) * np.array([0.1, 0.05, 0.02])
    return points


def test_setting_names_parse_and_refuse_what_is_not_a_setting():
    assert setting_name(2, 32) == "rate2_bins32" and parse_setting("rate0.5_bins64") == (0.5, 64)
    for bad in ("rate2", "bins32_rate2", "rate0_bins32", "rate2_bins1", "ratex_bins32"):
        with pytest.raises(ValueError, match="not a population setting"):
            parse_setting(bad)


def test_marked_parts_name_their_setting_and_only_where_the_distributions_matter():
    assert vector_parts("fourier_polynomial:rate2_bins32+view_polynomial") == (
        "fourier_polynomial:rate2_bins32", "view_polynomial")
    assert vector_settings("fourier_polynomial+histogram_polynomial:rate10_bins32") == ["rate10_bins32"]
    assert at_setting("fourier_polynomial+view_polynomial", "rate2_bins32") == "fourier_polynomial:rate2_bins32+view_polynomial"
    assert at_setting("view_polynomial+ensemble_polynomial", "rate2_bins32") is None
    assert vector_label("fourier_polynomial:rate2_bins32") == "FP:rate2_bins32"
    with pytest.raises(ValueError, match="does not depend on the shape distributions"):
        vector_parts("view_polynomial:rate2_bins32")
    with pytest.raises(ValueError, match="unknown or repeated"):
        vector_parts("fourier_polynomial:rate2_bins32+fourier_polynomial:rate2_bins32")


def test_the_run_s_own_setting_recomputed_reproduces_its_descriptors(cloud, feature_params):
    own = uniform_setting(feature_params)
    rate, bins = parse_setting(own)
    document = extract_features(cloud, feature_params, 11)
    recomputed, seconds = descriptors_at_population(cloud, feature_params, rate, [bins], 11)[bins]
    assert seconds > 0
    for name, entry in document["descriptors"].items():
        assert numbers(recomputed[name]) == numbers(entry), name
    other, _ = descriptors_at_population(cloud, feature_params, 2.0, [bins], 11)[bins]
    assert other["D2"]["histogram"]["n_samples"] > document["descriptors"]["D2"]["histogram"]["n_samples"]


def test_a_marked_vector_reads_its_setting_and_marks_only_the_attributes_that_depend_on_it(cloud, feature_params):
    features = extract_features(cloud, feature_params, 11)
    rate, bins = 2.0, 16
    descriptors, _ = descriptors_at_population(cloud, feature_params, rate, [bins], 11)[bins]
    features = with_population({"features": features}, "rate2_bins16", descriptors)["features"]
    own_names, own_values = vector_attributes(features, "fourier_polynomial")
    names, values = vector_attributes(features, "fourier_polynomial:rate2_bins16")
    assert len(names) == len(own_names) == 203
    marked = [n for n in names if n.endswith(":rate2_bins16")]
    assert len(marked) == 203 - 2 - 21 and all(n.split(".")[0] in descriptors for n in marked)
    shared = {n: v for n, v in zip(names, values) if not n.endswith(":rate2_bins16")}
    assert shared == {n: v for n, v in zip(own_names, own_values) if n in shared}  # size, symmetry, poly
    assert values != own_values
    joined, _ = vector_attributes(features, "fourier_polynomial+fourier_polynomial:rate2_bins16")
    assert len(joined) == 203 + 180  # size, symmetry and the surface once
    hist_names, _ = vector_attributes(features, "histogram_polynomial:rate2_bins16")
    assert sum(n.endswith(":rate2_bins16") for n in hist_names) == 10 * bins
    with pytest.raises(CloudsigError, match="no descriptors at rate10_bins32"):
        vector_attributes(features, "fourier_polynomial:rate10_bins32")
    assert at_population(features, None) is features


def test_the_population_settings_expand_the_candidate_vectors_once_each():
    settings = {"vectors": ["fourier_polynomial", "view_polynomial", "fourier_polynomial+view_polynomial"],
                "populations": [{"sampling_rate": 0.5, "bins": 64}, {"sampling_rate": 2.0, "bins": 32}]}
    assert candidate_vectors(settings, run_setting="rate0.5_bins64") == [
        "fourier_polynomial", "view_polynomial", "fourier_polynomial+view_polynomial",
        "fourier_polynomial:rate2_bins32", "fourier_polynomial:rate2_bins32+view_polynomial"]
    assert population_settings(settings, "rate0.5_bins64") == ["rate2_bins32"]
    assert population_settings(settings, None) == ["rate0.5_bins64", "rate2_bins32"]
    assert candidate_vectors({"vectors": ["fourier_polynomial"]}) == ["fourier_polynomial"]


def test_documents_without_a_candidate_s_setting_are_refused_before_any_fit(feature_params, cloud):
    from cloudsig.recognizer.training import train_recognizer

    document = {"object_id": "a", "label": "x", "split": "all", "parameters": feature_params,
                "features": extract_features(cloud, feature_params, 1)}
    settings = {"vectors": ["fourier_polynomial"], "populations": [{"sampling_rate": 2.0, "bins": 32}]}
    with pytest.raises(CloudsigError, match="read the descriptors at rate2_bins32, which the feature documents lack"):
        train_recognizer([document], settings, {}, 1)


def test_a_population_file_that_lacks_an_object_is_refused_by_name():
    documents = [{"object_id": "a", "features": {}}, {"object_id": "b", "features": {}}]
    with pytest.raises(CloudsigError, match=r"pop\.json: no descriptors at rate2_bins32 for 1 objects \(first b\)"):
        attach_population(documents, {"setting": "rate2_bins32", "descriptors": {"a": {}}}, "pop.json")


def test_batches_merge_by_setting_and_an_object_in_two_batches_is_refused():
    parts = [("b1.json", {"setting": "rate2_bins32", "descriptors": {"a": {}}}),
             ("b2.json", {"setting": "rate2_bins32", "descriptors": {"b": {}}}),
             ("c1.json", {"setting": "rate10_bins32", "descriptors": {"a": {}, "b": {}}})]
    merged = merged_populations(parts)
    assert {s: sorted(p["descriptors"]) for s, p in merged.items()} == {"rate2_bins32": ["a", "b"],
                                                                         "rate10_bins32": ["a", "b"]}
    with pytest.raises(CloudsigError, match=r"b3\.json: object b is in another batch's descriptors at rate2_bins32"):
        merged_populations([*parts, ("b3.json", {"setting": "rate2_bins32", "descriptors": {"b": {}}})])


def _documents_whose_own_descriptors_are_shuffled(run):
    """The small run's documents with their true descriptors at ``rate7_bins32`` and, as their
    own, the descriptors of other objects (a fixed permutation): only the marked vector carries
    the classes."""
    from cloudsig.features.extraction import read_feature_document

    documents = [d for d in (read_feature_document(p) for p in sorted((run / "features").glob("*.json")))
                 if "excluded" not in d]
    order = np.random.default_rng(0).permutation(len(documents))
    shuffled = []
    for document, source in zip(documents, order):
        features = {**document["features"], "descriptors": documents[source]["features"]["descriptors"]}
        shuffled.append(with_population({**document, "features": features}, "rate7_bins32",
                                        document["features"]["descriptors"]))
    return shuffled


@pytest.mark.slow
def test_the_choice_reads_the_marked_setting_s_descriptors(small_workflow_run):
    """Own descriptors shuffled across objects, the true ones at a marked setting: the choice
    must find the marked vector, which it can only by reading that setting's descriptors."""
    import yaml

    from cloudsig.recognizer.training import train_recognizer

    run = small_workflow_run / "results"
    documents = _documents_whose_own_descriptors_are_shuffled(run)
    own, _ = build_matrix(documents, "fourier_polynomial")
    marked, _ = build_matrix(documents, "fourier_polynomial:rate7_bins32")
    assert not np.array_equal(own.iloc[:, 5].to_numpy(), marked.iloc[:, 5].to_numpy())
    config = yaml.safe_load((run / "report" / "config_used.yaml").read_text(encoding="utf-8"))
    settings = {**config["recognizer"], "vectors": ["fourier_polynomial"], "soft_vote": False,
                "populations": [{"sampling_rate": 7.0, "bins": 32}],
                "models": {"forest_20": config["recognizer"]["models"]["forest_20"]}}
    _, metadata, report = train_recognizer(documents, settings, config["learning"]["hyperparameters"], 7,
                                           run_setting="rate0.5_bins32")
    assert report["recognizer_settings"]["vectors"] == ["fourier_polynomial", "fourier_polynomial:rate7_bins32"]
    scores = {f["candidate"]: f["accuracy"] for f in report["selection"]["finalists"]}
    assert scores["forest_20@fourier_polynomial:rate7_bins32"] > scores["forest_20@fourier_polynomial"] + 0.2
    assert metadata["vector"] == "fourier_polynomial:rate7_bins32"


@pytest.mark.slow
def test_the_workflow_computes_each_setting_once_and_a_marked_model_predicts_a_new_file(small_workflow_run, tmp_path):
    """The small configuration's recognizer tries FP at 2 N tuples and 32 bins: the population
    jobs (one a batch) hold every object's descriptors once, with their provenance, and a recognizer on that vector
    predicts a new mesh, re-computing the setting's descriptors for it."""
    import yaml

    from cloudsig import Recognizer
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.recognizer.persistence import read_metadata
    from cloudsig.recognizer.training import save_recognizer, train_recognizer

    from test_public_api import BOX_OBJ

    run = small_workflow_run / "results"
    batches = sorted((run / "recognizer/populations/rate2_bins32").glob("*.json"))
    parts = [(str(path), json.loads(path.read_text(encoding="utf-8"))) for path in batches]
    assert len(parts) == 2  # the small run's two batches
    population = merged_populations(parts)["rate2_bins32"]
    documents = [d for d in (read_feature_document(p) for p in sorted((run / "features").glob("*.json")))
                 if "excluded" not in d]
    assert sorted(population["descriptors"]) == sorted(d["object_id"] for d in documents)
    for _, part in parts:
        assert part["provenance"]["stage"] == "population" and part["provenance"]["code"]["git"]
    report = json.loads((run / "recognizer/selection.json").read_text(encoding="utf-8"))
    assert "fourier_polynomial:rate2_bins32" in report["recognizer_settings"]["vectors"]
    config = yaml.safe_load((run / "report" / "config_used.yaml").read_text(encoding="utf-8"))
    settings = {**config["recognizer"], "vectors": ["fourier_polynomial:rate2_bins32"], "populations": [],
                "models": {"forest_20": config["recognizer"]["models"]["forest_20"]}}
    documents = attach_population(documents, population, "population")
    estimator, metadata, evidence = train_recognizer(documents, settings, config["learning"]["hyperparameters"], 7)
    model, evidence_path = tmp_path / "marked.skops", tmp_path / "marked.json"
    pipeline = read_metadata(str(run / "recognizer/recognizer.skops"))["pipeline"]
    save_recognizer(estimator, metadata, evidence, pipeline, config["dataset"], "digest", str(model), str(evidence_path))
    (tmp_path / "box.obj").write_text(BOX_OBJ, encoding="utf-8")
    result = Recognizer(str(model)).predict(str(tmp_path / "box.obj"))
    assert result["ok"], result
    assert sum(c.endswith(":rate2_bins32") for c in metadata["columns"]) == 180
