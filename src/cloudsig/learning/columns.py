"""The columns of a feature matrix and their encoding for scikit-learn (Section 5.2).

A matrix (Section 4.4) has the meta columns ``object_id``, ``label`` and ``split`` and the
attribute columns; :func:`encode_features` turns the attributes into the float array the
models of :mod:`cloudsig.learning.models` are fitted on.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from cloudsig.catalog.descriptors import SIZE_CLASSES
from cloudsig.errors import CloudsigError

__all__ = [
    "META_COLUMNS",
    "NOMINAL_COLUMNS",
    "SIZE_CLASS_ORDER",
    "attribute_columns",
    "encode_features",
]

#: Matrix columns that are not attributes.
META_COLUMNS: tuple[str, ...] = ("object_id", "label", "split")

#: Attributes that are nominal in the dissertation's data (Weka would treat them as such).
NOMINAL_COLUMNS: tuple[str, ...] = ("size_class",)

#: Order of the size classes (Section 4.2), smallest first.
SIZE_CLASS_ORDER: tuple[str, ...] = SIZE_CLASSES


# --------------------------------------------------------------------------------------
# features
# --------------------------------------------------------------------------------------
def nominal_attributes(columns: Sequence[str]) -> dict[int, int]:
    """The nominal attributes among ``columns`` as ``{column index: number of values}``, as
    Weka reads them from an ARFF header: ``size_class`` with the five classes of Table 4.2,
    whatever values a training set shows. The learners that can split one branch per value
    (Weka's RandomTree in the forest) take it from :func:`cloudsig.learning.models.build_model`."""
    return {j: len(SIZE_CLASS_ORDER) for j, column in enumerate(columns) if column in NOMINAL_COLUMNS}


def attribute_columns(df: pd.DataFrame) -> list[str]:
    """Return the attribute columns of a feature matrix: every column but object_id/label/split.

    The order is the matrix's own (Section 4.4 feature vectors: size class, symmetry,
    descriptor coefficients, polynomial surface coefficients).
    """
    return [str(c) for c in df.columns if c not in META_COLUMNS]


def encode_features(
    df: pd.DataFrame, columns: Sequence[str], dtype: type = np.float64
) -> NDArray[np.floating]:
    """Encode matrix columns as a float array for scikit-learn (Section 5.2).

    ``size_class`` (an ordered nominal, Section 4.2) becomes its ordinal code 0..4 in
    :data:`SIZE_CLASS_ORDER`; every other column is taken as numeric. Missing values stay NaN
    (trees and forests handle them; the MLP pipeline imputes column means). A finite value
    beyond float32's range (the text's own free gauss8 fits can give cancelling amplitudes of
    1e42, past 3.4e38) is clipped to float32's largest value, whatever ``dtype``, with a warning
    naming its columns: cast to float32 it would become infinite, and scikit-learn's trees
    split in float32 whatever they are given.

    Raises
    ------
    CloudsigError
        If a column is missing, a size class is unknown or a value is not numeric.
    """
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise CloudsigError(f"feature matrix lacks columns {missing[:5]}")
    out = np.empty((len(df), len(columns)), dtype=np.float64)
    code = {name: i for i, name in enumerate(SIZE_CLASS_ORDER)}
    for j, col in enumerate(columns):
        values = df[col]
        if col == "size_class":
            as_str = values.astype("string")
            mapped = as_str.map(code)
            bad = sorted({str(v) for v, m in zip(as_str, mapped) if pd.isna(m) and not pd.isna(v)})
            if bad:
                raise CloudsigError(
                    f"size_class: unknown value(s) {bad}; allowed {list(SIZE_CLASS_ORDER)}"
                )
            out[:, j] = mapped.astype("float64").to_numpy(dtype=np.float64, na_value=np.nan)
        else:
            try:
                out[:, j] = pd.to_numeric(values, errors="raise").to_numpy(
                    dtype=np.float64, na_value=np.nan
                )
            except (TypeError, ValueError) as exc:
                raise CloudsigError(f"column '{col}' is not numeric: {exc}") from exc
    limit = float(np.finfo(np.float32).max)
    beyond = np.isfinite(out) & (np.abs(out) > limit)
    if beyond.any():
        import warnings

        names = [columns[j] for j in np.flatnonzero(beyond.any(axis=0))]
        warnings.warn(f"{int(beyond.sum())} value(s) beyond the range of float32 clipped to "
                      f"+-{limit:.3g} in column(s) {names[:5]}{' ...' if len(names) > 5 else ''}", stacklevel=2)
        out = np.where(beyond, np.sign(out) * limit, out)
    return out.astype(dtype, copy=False)

