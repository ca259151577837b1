"""The statistics of the verdicts under their former name: :mod:`.uncertainty` (how sure a
cross-validated score is: corrected standard errors and intervals, the binomial error, the
one-standard-error rule) and :mod:`.paired_tests` (whether one model beat another: the
corrected resampled t-test, McNemar's test). New code imports from those modules; this one
keeps the old import path working.
"""

from __future__ import annotations

from cloudsig.learning.metrics.paired_tests import (
    MCNEMAR_METHOD,
    PAIRED_METHOD,
    McNemarTest,
    PairedTest,
    corrected_resampled_ttest,
    holdout_paired_test,
    mcnemar_test,
)
from cloudsig.learning.metrics.uncertainty import (
    Estimate,
    binomial_standard_error,
    clipped_interval,
    corrected_variance_factor,
    fold_standard_error,
    fold_values,
    mean_estimate,
    one_standard_error_choice,
    test_train_ratio,
)

__all__ = [
    "MCNEMAR_METHOD",
    "PAIRED_METHOD",
    "Estimate",
    "McNemarTest",
    "PairedTest",
    "binomial_standard_error",
    "clipped_interval",
    "corrected_resampled_ttest",
    "corrected_variance_factor",
    "fold_standard_error",
    "fold_values",
    "holdout_paired_test",
    "mcnemar_test",
    "mean_estimate",
    "one_standard_error_choice",
    "test_train_ratio",
]
