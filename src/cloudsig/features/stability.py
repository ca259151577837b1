"""How stable is each signature coefficient? Re-sampling noise against class differences.

A coefficient is a useful attribute (Chapter 5) only if it changes less when the same object is
sampled again than it does from one class to the next. The report re-computes the features of
a sample of objects several times, each time with a new random stream for the shape
distributions' tuples (4.3.5) and under a random rotation (the features claim rotation
invariance, 5.2.2), and splits each attribute's variance over those rows into

* the **noise share**: the variance between the repeats of one object (re-sampling noise);
* the **class share**: the variance between the class means (what a learner can use),

both as fractions of the attribute's total variance, and their **Fisher ratio**, the mean
square between classes over the mean square within objects (a one-way ANOVA F statistic).

The statistic is computed on ranks by default: a tree only sees the order of an attribute's
values, and one cancelling amplitude of 10^4 must not decide a variance.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cloudsig.data.primitives import random_rotation


def coefficient_values(document: Mapping[str, Any]) -> dict[str, float]:
    """Every fitted coefficient of one feature document, by attribute name.

    Names follow the matrices (``<descriptor>.<model>.<coefficient>``, ``poly.<pij>``), with
    every fit family of every descriptor, plus ``symmetry``. A failed fit gives NaN.
    """
    values: dict[str, float] = {"symmetry": float(document["symmetry"])}
    for descriptor, entry in document["descriptors"].items():
        for model, fit in entry["fits"].items():
            for name, value in zip(fit["coefficient_names"], fit["coefficients"]):
                values[f"{descriptor}.{model}.{name}"] = np.nan if value is None else float(value)
    poly = document["poly_surface"]
    for name, value in zip(poly["coefficient_names"], poly["coefficients"]):
        values[f"poly.{name}"] = np.nan if value is None else float(value)
    return values


def attribute_group(attribute: str) -> tuple[str, str]:
    """``(descriptor, family)`` of an attribute name: ``D2.gauss.a3`` -> ``("D2", "gauss")``;
    ``poly.p10`` -> ``("poly", "poly")``; ``symmetry`` -> ``("symmetry", "symmetry")``."""
    parts = attribute.split(".")
    if len(parts) == 3:
        return parts[0], parts[1]
    return parts[0], parts[0]


def repeat_seed(seed: int, object_seed: int, repeat: int) -> np.random.Generator:
    """The random stream of one repeat of one object (rotation, point order, tuple seed)."""
    return np.random.default_rng([int(seed), 5000, int(object_seed) % (2**32), int(repeat)])


def repeat_features(
    points: NDArray[np.float64],
    params: Mapping[str, Any],
    object_seed: int,
    n_repeats: int,
    seed: int,
) -> list[dict[str, float]]:
    """The coefficients of ``n_repeats`` re-computations of one object's features.

    Each repeat rotates the cloud by a random rotation about its centroid, shuffles the point
    order and draws the shape distributions' tuples from a new seed.
    """
    from cloudsig.features.extraction import extract_features

    centre = points.mean(axis=0)
    repeats = []
    for repeat in range(n_repeats):
        rng = repeat_seed(seed, object_seed, repeat)
        moved = (points[rng.permutation(len(points))] - centre) @ random_rotation(rng).T + centre
        tuple_seed = int(rng.integers(0, 2**31 - 1))
        repeats.append(coefficient_values(extract_features(moved, params, tuple_seed)))
    return repeats


def _average_ranks(values: NDArray[np.float64]) -> NDArray[np.float64]:
    from scipy.stats import rankdata

    return rankdata(values, method="average").astype(np.float64)


def variance_shares(
    values: ArrayLike, objects: Sequence[str], classes: Sequence[str], ranks: bool = True
) -> dict[str, float]:
    """Noise share, class share and Fisher ratio of one attribute over repeated rows.

    ``values[i]`` is row i's value, ``objects[i]`` its object and ``classes[i]`` that object's
    class. Every object needs at least two rows, and there must be at least two classes.

    * ``noise_share`` = sum over rows of (x - mean of its object)^2 / total sum of squares;
    * ``class_share`` = sum over rows of (mean of its class - grand mean)^2 / total (eta^2);
    * ``fisher_ratio`` = [SS_class / (C - 1)] / [SS_noise / (N - O)] with C classes, O
      objects and N rows (inf when the repeats agree exactly, NaN for a constant attribute).

    A constant attribute (or one with a NaN) has NaN shares: it carries nothing to compare.
    """
    x = np.asarray(values, dtype=np.float64)
    object_codes = np.unique(np.asarray(objects), return_inverse=True)[1]
    class_codes = np.unique(np.asarray(classes), return_inverse=True)[1]
    n_rows, n_objects, n_classes = x.size, object_codes.max() + 1, class_codes.max() + 1
    if n_rows != len(objects) or n_rows != len(classes):
        raise ValueError("values, objects and classes differ in length")
    if n_rows - n_objects < 1 or n_classes < 2:
        raise ValueError("need two classes and at least one object with two rows")
    nan = {"noise_share": np.nan, "class_share": np.nan, "fisher_ratio": np.nan}
    if not np.isfinite(x).all():
        return nan
    if ranks:
        x = _average_ranks(x)
    centred = x - x.mean()
    total = float(centred @ centred)
    if not total > 0.0:
        return nan
    object_means = np.bincount(object_codes, weights=x) / np.bincount(object_codes)
    class_means = np.bincount(class_codes, weights=x) / np.bincount(class_codes)
    noise = float(np.sum((x - object_means[object_codes]) ** 2))
    between = float(np.sum((class_means[class_codes] - x.mean()) ** 2))
    mean_square_class = between / (n_classes - 1)
    mean_square_noise = noise / (n_rows - n_objects)
    fisher = mean_square_class / mean_square_noise if mean_square_noise > 0.0 else np.inf
    return {"noise_share": noise / total, "class_share": between / total, "fisher_ratio": fisher}


def stability_table(rows: pd.DataFrame, ranks: bool = True) -> pd.DataFrame:  # noqa: F821
    """Per attribute: descriptor, family, noise share, class share, Fisher ratio.

    ``rows`` has one row per (object, repeat) with columns ``object_id``, ``class`` and one
    column per attribute (as :func:`coefficient_values` names them).
    """
    import pandas as pd

    attributes = [c for c in rows.columns if c not in ("object_id", "class", "repeat")]
    records = []
    for attribute in attributes:
        descriptor, family = attribute_group(attribute)
        shares = variance_shares(rows[attribute].to_numpy(), rows["object_id"].tolist(),
                                 rows["class"].tolist(), ranks=ranks)
        records.append({"attribute": attribute, "descriptor": descriptor, "family": family, **shares})
    return pd.DataFrame.from_records(records)


def _count_missing(values: pd.Series) -> int:  # noqa: F821
    return int(values.isna().sum())


def group_summary(table: pd.DataFrame) -> pd.DataFrame:  # noqa: F821
    """Median noise share, class share and Fisher ratio per (descriptor, family), with the
    number of attributes, of those without shares (constant or NaN: the medians skip them,
    :func:`variance_shares`) and of those whose noise exceeds their class signal."""
    grouped = table.groupby(["descriptor", "family"], sort=False)
    summary = grouped.agg(
        attributes=("attribute", "size"),
        no_shares=("noise_share", _count_missing),
        noise_share=("noise_share", "median"),
        class_share=("class_share", "median"),
        fisher_ratio=("fisher_ratio", "median"),
    ).reset_index()
    noisy = (table["noise_share"] > table["class_share"]).groupby(
        [table["descriptor"], table["family"]], sort=False).sum()
    summary["noisier_than_class"] = noisy.to_numpy().astype(int)
    return summary


def family_summary(table: pd.DataFrame) -> pd.DataFrame:  # noqa: F821
    """Median noise share, class share and Fisher ratio per fit family (all descriptors), with
    the counts of :func:`group_summary`'s first two columns."""
    return table.groupby("family", sort=True).agg(
        attributes=("attribute", "size"),
        no_shares=("noise_share", _count_missing),
        noise_share=("noise_share", "median"),
        class_share=("class_share", "median"),
        fisher_ratio=("fisher_ratio", "median"),
    ).reset_index()


#: Fit families in the order the report lists them.
FAMILY_ORDER = ("gauss", "sin", "fourier", "poly", "symmetry")


def family_rank(family: str) -> int:
    """The place of a fit family in :data:`FAMILY_ORDER` (unknown ones last)."""
    return FAMILY_ORDER.index(family) if family in FAMILY_ORDER else len(FAMILY_ORDER)


def _rounded(frame: pd.DataFrame) -> pd.DataFrame:  # noqa: F821
    out = frame.copy()
    for column in ("noise_share", "class_share"):
        out[column] = out[column].round(3)
    out["fisher_ratio"] = out["fisher_ratio"].round(2)
    return out


def stability_markdown(table: pd.DataFrame, groups: pd.DataFrame, rows: pd.DataFrame,  # noqa: F821
                       settings: Mapping[str, Any]) -> str:
    """The stability report as Markdown: how it was measured, the per-family medians and the
    per-descriptor table."""
    from cloudsig.tabular import to_markdown

    n_objects = rows["object_id"].nunique()
    n_classes = rows["class"].nunique()
    intro = (
        f"{n_objects} objects of {n_classes} classes, {int(settings['n_repeats'])} re-computations "
        "each (a new seed for the shape distributions' tuples and a random rotation each time). "
        "Per attribute, on ranks: noise share = variance between the repeats of one object / "
        "total; class share = variance between class means / total; Fisher ratio = mean square "
        "between classes / mean square within objects. Medians over each group's attributes that "
        "have shares; 'no_shares' counts those that do not (constant over every row, such as "
        "the fixed gauss centres and sin frequencies, or with a failed fit); "
        "'noisier' counts the attributes whose noise share exceeds their class share."
    )
    families = family_summary(table).sort_values("family", key=lambda s: s.map(family_rank))
    return "\n".join(
        [
            "# Coefficient stability",
            "",
            intro,
            "",
            to_markdown(_rounded(families), title="By fit family"),
            to_markdown(_rounded(groups), title="By descriptor and fit family"),
        ]
    )
