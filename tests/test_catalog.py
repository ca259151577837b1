"""The study catalog: the schema, the config and the library agree with it, and its entries say
what the code does (a model's hyperparameter sections are the ones its construction reads)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from cloudsig.catalog import descriptors as D
from cloudsig.catalog import figures as F
from cloudsig.catalog import models as M
from cloudsig.catalog.layout import Layout

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def schema() -> dict:
    return yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def config() -> dict:
    return yaml.safe_load((ROOT / "config.yaml").read_text(encoding="utf-8"))


def test_schema_enums_are_the_catalog(schema):
    learning = schema["properties"]["learning"]["properties"]
    assert learning["vectors"]["items"]["enum"] == list(D.VECTOR_NAMES)
    assert learning["models"]["items"]["enum"] == list(M.MODEL_NAMES)
    assert list(learning["hyperparameters"]["properties"]) == list(M.HYPERPARAMETER_SECTIONS)
    assert list(schema["properties"]["descriptors"]["properties"]) == list(D.DESCRIPTOR_NAMES)


def test_config_defaults_name_the_catalog(config):
    from cloudsig.learning.models import DEFAULT_HYPERPARAMETERS

    assert list(config["descriptors"]) == list(D.DESCRIPTOR_NAMES)
    assert config["learning"]["vectors"] == list(D.VECTOR_NAMES)
    assert config["learning"]["models"] == list(M.STUDY_MODEL_NAMES)
    assert list(config["learning"]["hyperparameters"]) == list(M.HYPERPARAMETER_SECTIONS)
    assert list(DEFAULT_HYPERPARAMETERS) == list(M.HYPERPARAMETER_SECTIONS)


def test_the_library_reads_its_vocabulary_from_the_catalog():
    from cloudsig.features.distributions import DESCRIPTORS, POINTS_PER_TUPLE
    from cloudsig.features.extraction import CURVE_MODELS, VECTORS
    from cloudsig.features.geometry import SIZE_CLASSES
    from cloudsig.learning.analyses.impact import DESCRIPTOR_GROUP, GROUP_ORDER
    from cloudsig.learning.models import MODEL_NAMES, SIZE_CLASS_ORDER

    assert DESCRIPTORS == D.DESCRIPTOR_NAMES and GROUP_ORDER == D.GROUP_NAMES
    assert SIZE_CLASSES == SIZE_CLASS_ORDER == D.SIZE_CLASSES
    assert MODEL_NAMES == list(M.MODEL_NAMES)
    assert POINTS_PER_TUPLE == {"D1": 2, "D2": 1, "A1": 3, "A2": 2, "T1": 4, "T2": 3,
                                "Ar1": 3, "Ar2": 2, "V1": 4, "V2": 3}
    assert CURVE_MODELS["A1"] == ("sin", "fourier") and CURVE_MODELS["Ar2"] == ("gauss", "fourier")
    assert VECTORS["gaussian_sinusoid_polynomial"]["T2"] == "sin"
    assert DESCRIPTOR_GROUP["Ar1"] == "area" and DESCRIPTOR_GROUP["V2"] == "volume"


def test_vector_lengths_are_table_4_3s():
    """2 nominal/symmetry attributes + one fit per descriptor + 21 Poly(5,5) coefficients."""
    poly = len(D.coefficient_names("poly"))
    lengths = {
        name: 2 + sum(len(D.coefficient_names(family)) for family in v.curve_of.values()) + poly
        for name, v in D.VECTORS.items()
    }
    assert lengths == {"fourier_polynomial": 203, "gaussian_sinusoid_polynomial": 263}


def test_groups_partition_the_attributes():
    members = [m for g in D.GROUPS.values() for m in g.members]
    assert sorted(members) == sorted([*D.DESCRIPTOR_NAMES, "size_class", "symmetry", "poly"])
    assert D.GROUPS["torsion"].label == "torsion (T1, T2)"


def test_coefficient_names_and_orders_round_trip():
    assert D.coefficient_names("gauss", 2) == ("a1", "b1", "c1", "a2", "b2", "c2")
    assert D.coefficient_names("fourier", 1) == ("a0", "a1", "b1", "w")
    assert D.coefficient_names("poly", 2) == ("p00", "p10", "p01", "p20", "p11", "p02")
    for family in D.CURVE_FAMILIES:
        for order in (1, 3, 8):
            assert D.curve_order(family, len(D.coefficient_names(family, order))) == order
    assert D.coefficient_names("sin", np.int64(2)) == D.coefficient_names("sin", 2)
    for bad in (0, -1, 2.0, True):
        with pytest.raises(ValueError):
            D.coefficient_names("gauss", bad)


def test_distribution_figure_numbers_are_the_dissertations():
    """D1 4.8-4.12, D2 4.13-4.17, A1 4.18, A2 4.23; 4.28 is the torsion sketch; V2 4.54-4.58."""
    firsts = {d: F.distribution_number(d, 0) for d in D.DESCRIPTOR_NAMES}
    assert firsts == {"D1": 8, "D2": 13, "A1": 18, "A2": 23, "T1": 29, "T2": 34,
                      "Ar1": 39, "Ar2": 44, "V1": 49, "V2": 54}
    assert F.example_number("distribution", 4, "V2") == "4.58"
    assert F.example_number("views", 0) == "4.2" and F.example_number("poly", 4) == "4.63"


def test_figure_and_table_numbers_are_unique():
    numbers = [f.number for f in F.FIGURES.values()]
    numbers += [F.example_number(family, p) for family in ("views", "poly") for p in range(5)]
    numbers += [F.example_number("distribution", p, d) for d in D.DESCRIPTOR_NAMES for p in range(5)]
    numbers += [s["number"] for s in F.model_figures(list(M.MODEL_NAMES))]
    numbers += [s["number"] for s in F.impact_figures(list(D.VECTOR_NAMES))] + [F.CONFUSION_NUMBER]
    assert len(numbers) == len(set(numbers))
    assert len({t.number for t in F.TABLES.values()}) == len(F.TABLES)


def test_every_catalogue_figure_has_its_report_caption():
    report = ROOT / "workflow/report"
    missing = [key for key in F.FIGURES if not (report / f"{key}.rst").is_file()]
    missing += [f"table_{key}" for key in F.TABLES if not (report / f"table_{key}.rst").is_file()]
    assert not missing


def test_layout_moves_with_its_root():
    layout = Layout("elsewhere")
    assert layout.run_metrics == "elsewhere/learning/runs/{vector}/{model}.json"
    assert layout.matrix("arff").format(vector="fourier_polynomial") == "elsewhere/matrices/fourier_polynomial.arff"
    assert F.figure_stem("3.1", "x", layout) == "elsewhere/figures/fig_3_1_x"
    paths = layout.summary_inputs(["fourier_polynomial"], {"boot": "boot_001"})
    assert paths["examples"] == {"boot": "elsewhere/features/boot_001.json"}
    assert all(p.startswith("elsewhere/") for p in paths["vectors"]["fourier_polynomial"].values())


# ------------------------------------------------------------------ model hyperparameter sections

#: Per section, a value that makes building or fitting fail when the section is read.
POISON = {
    "tree": {"criterion": "no_such_criterion"},
    "mlp": {"scale": "no_such_scale"},
    "forest": {"n_estimators": "many"},
    "bagging": {"n_estimators": "many"},
    "boosting": {"n_estimators": "many"},
    "stacking": {"cv_folds": "many"},
    "gradient_boosting": {"max_iter": "many"},
    "linear": {"C": "much"},
}
QUICK = {"mlp": {"epochs": 3}, "stacking": {"cv_folds": 2}, "gradient_boosting": {"max_iter": 3}}


def _build_and_fit(model: str, hyperparameters: dict) -> None:
    from cloudsig.learning.models import build_model

    rng = np.random.default_rng(0)
    X = rng.normal(size=(36, 4))
    y = np.repeat(np.array(["a", "b", "c"]), 12)
    build_model(model, hyperparameters, X.shape[1], 3, seed=1).fit(X, y)


def _poisoned(sections) -> dict:
    out = {s: dict(v) for s, v in QUICK.items()}
    for section in sections:
        out[section] = {**out.get(section, {}), **POISON[section]}
    return out


@pytest.mark.parametrize("model", M.MODEL_NAMES)
def test_a_model_reads_exactly_its_catalogued_sections(model):
    sections = M.MODELS[model].sections
    unread = [s for s in M.HYPERPARAMETER_SECTIONS if s not in sections]
    _build_and_fit(model, _poisoned(unread))  # poison in every section it does not read: fine
    for section in sections:
        with pytest.raises(Exception):  # noqa: B017 - sklearn, ConfigError or ValueError
            _build_and_fit(model, _poisoned([section]))


def test_the_study_models_are_the_twelve_of_the_dissertation():
    beyond = ("gradient_boosting", "linear")
    assert len(M.STUDY_MODEL_NAMES) == 12 and not set(beyond) & set(M.STUDY_MODEL_NAMES)
    assert M.MODEL_NAMES == (*M.STUDY_MODEL_NAMES, *beyond)
    assert all(not set(beyond) & set(members) for members in M.MODEL_FAMILIES.values())


def test_hyperparameter_sections_of_a_set_of_models():
    assert M.hyperparameter_sections(["tree"]) == ("tree",)
    assert M.hyperparameter_sections(["bagging_mlp", "forest"]) == ("mlp", "forest", "bagging")
    assert set(M.hyperparameter_sections(M.MODEL_FAMILIES["stacking"])) == {"tree", "mlp", "forest", "stacking"}
