"""Choosing the recognizer by nested cross-validation on the training rows (beyond the text).

The dissertation fixes its models (5.2) and reports each one's 10-fold accuracy. A recognizer
for a user's data has to *choose* a vector and a model, and the accuracy of the chosen one on
the folds that chose it is biased upwards. This module keeps the two apart:

- :func:`select` chooses among :class:`Candidate` s (a vector and a model) on a set of rows by
  successive halving (Jamieson and Talwalkar 2016; the idea of scikit-learn's
  ``HalvingGridSearchCV``): every candidate is cross-validated on a small stratified share of
  the rows and a share of its ensemble's members, the best ``1 / factor`` go on to ``factor``
  times more rows (then members), and so on until the finalists are cross-validated on every
  row at their own size; the survivors' ensembles grow by warm start. Among the finalists the one-standard-error rule
  (:func:`cloudsig.learning.metrics.uncertainty.one_standard_error_choice`) takes the simplest whose
  mean accuracy is within one standard error of the best: fewest trees, then fewest attributes.
- :func:`nested_estimate` runs that whole selection again inside each fold of an outer
  cross-validation and tests each fold's choice on the fold's held-out rows: the estimate of
  what the *procedure* achieves on unseen objects (Varma and Simon 2006; Cawley and Talbot 2010).

Only the rows passed in are ever read; the caller passes the training split alone, so no test
object can influence a choice (tests/test_selection.py poisons the test rows to show it).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

#: Progress of the rounds, their fits and the outer folds (the workflow's rule log shows it).
LOG = logging.getLogger("cloudsig.recognizer")

__all__ = [
    "Candidate",
    "Selection",
    "candidate_size",
    "choose_among_finalists",
    "corrected_standard_error",
    "fold_count",
    "halving_schedule",
    "combined_schedule",
    "member_schedule",
    "nested_estimate",
    "select",
    "stratified_order",
    "with_members",
    "with_share",
]


@dataclass(frozen=True)
class Candidate:
    """One recognizer to choose from: a feature vector and a model with its hyperparameter
    sections (merged over the study's, :func:`cloudsig.learning.models.resolve_hyperparameters`)."""

    name: str
    vector: str
    model: str
    hyperparameters: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)


@dataclass
class Selection:
    """What :func:`select` decided, and on which evidence.

    ``rounds`` lists each halving round's rows and every candidate's mean accuracy in it;
    ``finalists`` the last round's candidates with their mean, standard error and fold
    accuracies (the soft vote of the others among them, when it was scored); ``chosen`` and
    ``runner_up`` name candidates (``runner_up`` is the best-scoring finalist other than the
    chosen one, ``None`` with a single finalist). ``vote`` describes the soft vote: its
    members, their temperatures and its paired test against the best member.
    ``out_of_fold`` holds each finalist's out-of-fold probabilities of the last round's rows
    ``rows`` (columns: their sorted classes), which calibrate the chosen one without another CV.
    """

    chosen: str
    runner_up: str | None
    finalists: list[dict[str, Any]]
    rounds: list[dict[str, Any]]
    folds: int
    vote: dict[str, Any] | None = None
    out_of_fold: dict[str, NDArray[np.float64]] = field(default_factory=dict, repr=False)
    rows: NDArray[np.int64] | None = field(default=None, repr=False)

    def to_dict(self) -> dict[str, Any]:
        return {"chosen": self.chosen, "runner_up": self.runner_up, "folds": self.folds,
                "finalists": self.finalists, "rounds": self.rounds, "vote": self.vote}


def candidate_size(candidate: Candidate, n_classes: int, hyperparameters: Mapping[str, Any] | None = None) -> int:
    """Trees a candidate fits, the one-SE rule's first measure of simplicity: a forest's or a
    bag's members, AdaBoost's rounds, or gradient boosting's rounds times its trees per round
    (one per class beyond two). A single tree or network counts 1."""
    from cloudsig.catalog.models import MODELS
    from cloudsig.learning.models import resolve_hyperparameters

    hp = resolve_hyperparameters({**(hyperparameters or {}), **candidate.hyperparameters})
    family = MODELS[candidate.model].family
    if candidate.model == "gradient_boosting":
        return int(hp["gradient_boosting"]["max_iter"]) * (n_classes if n_classes > 2 else 1)
    if family in ("bagging", "boosting"):
        return int(hp[family]["n_estimators"])
    if candidate.model == "forest":
        return int(hp["forest"]["n_estimators"])
    return 1


#: The hyperparameter that sets each model family's ensemble size (what :func:`with_members` changes).
_SIZE_KEYS = {"forest": ("forest", "n_estimators"), "bagging": ("bagging", "n_estimators"),
              "boosting": ("boosting", "n_estimators"), "gradient_boosting": ("gradient_boosting", "max_iter")}


def _size_key(candidate: Candidate) -> tuple[str, str] | None:
    from cloudsig.catalog.models import MODELS

    if candidate.model in _SIZE_KEYS:
        return _SIZE_KEYS[candidate.model]
    return _SIZE_KEYS.get(MODELS[candidate.model].family)


def with_members(candidate: Candidate, members: int, hyperparameters: Mapping[str, Any] | None = None) -> Candidate:
    """``candidate`` with at most ``members`` ensemble members (trees of a forest, members of a
    bag, rounds of boosting), the same candidate otherwise; a single tree or network as it is."""
    from cloudsig.learning.models import resolve_hyperparameters

    key = _size_key(candidate)
    if key is None:
        return candidate
    section, name = key
    full = resolve_hyperparameters({**(hyperparameters or {}), **candidate.hyperparameters})[section][name]
    own = {s: dict(v) for s, v in candidate.hyperparameters.items()}
    own.setdefault(section, {})[name] = int(min(int(full), int(members)))
    return Candidate(candidate.name, candidate.vector, candidate.model, own)


def with_share(candidate: Candidate, divisor: int, min_members: int,
               hyperparameters: Mapping[str, Any] | None = None) -> Candidate:
    """``candidate`` with ``1 / divisor`` of its own ensemble size (rounded up, at least
    ``min_members``): the cheap stand-in an early round of halving on the ensemble's size
    scores. Every candidate gets the same share of its own budget, so a slow learner (300
    boosting rounds at a small learning rate) is not judged on 10 rounds beside a 10-tree forest."""
    key = _size_key(candidate)
    if key is None or divisor <= 1:
        return candidate
    own = candidate_size(candidate, 2, hyperparameters)
    return with_members(candidate, max(int(min_members), math.ceil(own / int(divisor))), hyperparameters)


def member_schedule(n_candidates: int, factor: int, finalists: int) -> list[int]:
    """The divisor of every candidate's ensemble size in each round of halving on the size:
    ``factor`` times less than the next round's, the last round 1 (their own size). There are
    as many rounds as cuts by ``factor`` take the candidates down to ``finalists``, plus the last;
    ``[1]`` when there is nothing to cut."""
    if factor < 2 or finalists < 1:
        raise ValueError("factor must be >= 2, finalists >= 1")
    cuts, survivors = 0, n_candidates
    while survivors > finalists:
        survivors = max(finalists, math.ceil(survivors / factor))
        cuts += 1
    return [factor ** (cuts - r) for r in range(cuts + 1)]


def combined_schedule(rows: Sequence[int], divisors: Sequence[int] | None) -> list[tuple[int, int]]:
    """The rounds of halving on two resources, as (rows, size divisor) pairs: the rows grow
    first (:func:`halving_schedule`), the ensembles' size last (:func:`member_schedule`), both
    reaching every row and the candidates' own size in the last round. Without ``divisors``,
    the rows alone at the candidates' own size."""
    if not divisors:
        return [(int(n), 1) for n in rows]
    total = max(len(rows), len(divisors))
    return [(int(rows[min(t, len(rows) - 1)]), int(divisors[max(0, t - (total - len(divisors)))]))
            for t in range(total)]


def fold_count(n_rows: int, folds_small: int, folds_large: int, large_from_rows: int) -> int:
    """Folds of a cross-validation on ``n_rows`` rows: ``folds_small`` below ``large_from_rows``,
    else ``folds_large`` (larger data need fewer folds for a precise mean, and each fold costs
    more)."""
    return int(folds_small if n_rows < large_from_rows else folds_large)


def stratified_order(labels: Sequence[Any], seed: int) -> NDArray[np.int64]:
    """A permutation of the rows whose every prefix is (as nearly as counts allow) stratified:
    each class's rows in a seeded random order, dealt round-robin by the share of the class
    seen so far. The halving rounds take prefixes, so each round's rows hold the previous
    round's."""
    y = np.asarray(list(labels)).astype(str)
    rng = np.random.default_rng([int(seed), 29])
    keys = np.empty(len(y))
    for label in np.unique(y):
        rows = np.flatnonzero(y == label)
        ranks = rng.permutation(len(rows))
        keys[rows] = (ranks + rng.uniform(0.0, 1.0)) / len(rows)  # position within the class, 0..1
    return np.argsort(keys, kind="stable").astype(np.int64)


def halving_schedule(n_rows: int, n_candidates: int, factor: int, min_rows: int, finalists: int) -> list[int]:
    """Rows per round of successive halving, the last round every row.

    Rounds are added while the candidates can still be cut to ``finalists`` (each round keeps
    ``ceil(n / factor)``) and the first round keeps at least ``min_rows`` rows; with few rows or
    few candidates it is one round, a plain cross-validation of every candidate.
    """
    if factor < 2 or min_rows < 1 or finalists < 1:
        raise ValueError("factor must be >= 2, min_rows and finalists >= 1")
    rounds, survivors = 1, n_candidates
    while survivors > finalists and n_rows / factor**rounds >= min_rows:
        rounds += 1
        survivors = max(finalists, math.ceil(survivors / factor))
    return [max(1, int(round(n_rows / factor ** (rounds - 1 - r)))) for r in range(rounds)]


def _fold_accuracy(X: NDArray, y: NDArray, train: NDArray, test: NDArray, candidate: Candidate,
                   hyperparameters: Mapping[str, Any] | None, seed: int) -> float:
    return _fold_fit(X, y, train, test, candidate, hyperparameters, seed)[0]


@dataclass
class _Scores:
    """One round's cross-validation: each candidate's fold accuracies, with ``keep`` each
    (candidate name, fold) estimator, and with probabilities each candidate's out-of-fold
    probabilities of the round's rows (in their order) and the folds as positions in them."""

    accuracies: list[list[float]]
    fitted: dict[tuple[str, int], Any]
    out_of_fold: list[NDArray[np.float64]] | None
    folds: list[tuple[NDArray[np.intp], NDArray[np.intp]]]


def _size_parameter(estimator: Any) -> str | None:
    """The parameter that sets an estimator's ensemble size where a warm start can grow it
    (:class:`~cloudsig.learning.estimators.random_forest.WekaRandomForest`,
    :class:`~cloudsig.learning.estimators.boosting.AdaBoostM1`, scikit-learn's bagging, forest
    and histogram gradient boosting), else None."""
    params = estimator.get_params(deep=False)
    if "warm_start" not in params:
        return None
    return next((name for name in ("n_estimators", "max_iter") if name in params), None)


def _fold_fit(X: NDArray, y: NDArray, train: NDArray, test: NDArray, candidate: Candidate,
              hyperparameters: Mapping[str, Any] | None, seed: int, grown: Any = None,
              keep: bool = False, classes: NDArray | None = None) -> tuple[float, Any, NDArray | None]:
    """A candidate's accuracy on one fold, its fitted estimator when ``keep`` is set and, given
    the ``classes`` (sorted), its probabilities of the test rows in their columns.

    ``grown`` is the same candidate's estimator fitted on the same training rows in an earlier
    round with fewer members: a warm start adds the members it lacks, and the grown ensemble
    is the one a fresh fit of the candidate's size gives (each estimator's warm start replays
    or keeps its random stream), so the scores are those of fresh fits at a fraction of the
    cost. A model without members (a tree, a network) fitted before is scored as it is."""
    from cloudsig.learning.model_selection.evaluation import class_probabilities
    from cloudsig.learning.models import build_model

    hp = {**(hyperparameters or {}), **candidate.hyperparameters}
    estimator = build_model(candidate.model, hp, X.shape[1], len(np.unique(y[train])), seed)
    size = _size_parameter(estimator)
    if grown is not None and size is not None:
        target = estimator.get_params()[size]
        if grown.get_params()[size] != target:
            grown.set_params(**{size: target}).fit(X[train], y[train])
        estimator = grown
    elif grown is not None and grown.get_params() == estimator.get_params():
        estimator = grown
    else:
        if keep and size is not None:
            estimator.set_params(warm_start=True)
        estimator.fit(X[train], y[train])
    accuracy = float(np.mean(estimator.predict(X[test]) == y[test]))
    proba = None if classes is None else class_probabilities(estimator, X[test], classes)
    return accuracy, estimator if keep else None, proba


def _cross_validate(
    matrices: Mapping[str, NDArray], y: NDArray, rows: NDArray, candidates: Sequence[Candidate],
    folds: int, seed: int, hyperparameters: Mapping[str, Any] | None, jobs: int, label: str = "recognizer",
    grown: Mapping[tuple[str, int], Any] | None = None, keep: bool = False, probabilities: bool = False,
) -> _Scores:
    """Each candidate's fold accuracies on ``rows``, every candidate on the same Weka-style
    stratified folds (:func:`cloudsig.learning.model_selection.folds.make_folds`); with
    ``keep`` each (candidate name, fold) estimator, which a later round on the same rows
    passes back as ``grown`` to be grown instead of refitted (:func:`_fold_fit`); with
    ``probabilities`` the out-of-fold probabilities (:class:`_Scores`).

    A progress line (:mod:`cloudsig.progress`, job ``label``) follows each fit as its result
    arrives, in the tasks' order; the results and their order are those of a plain list."""
    from joblib import Parallel, delayed

    from cloudsig.learning.model_selection.folds import make_folds
    from cloudsig.progress import Progress

    grown = grown or {}
    split = make_folds(y[rows], n_folds=min(folds, len(rows)), seed=seed)[0]
    classes = np.unique(y[rows]) if probabilities else None
    tasks = [(c, fold, train, test) for c in candidates for fold, (train, test) in enumerate(split)]
    k = len(split)
    progress = Progress(label, len(tasks), "fit", logger=LOG)
    results = Parallel(n_jobs=jobs, return_as="generator")(
        delayed(_fold_fit)(matrices[c.vector], y, rows[train], rows[test], c, hyperparameters, seed,
                           grown.get((c.name, fold)), keep, classes)
        for c, fold, train, test in tasks
    )
    scores, fitted = [], {}
    out_of_fold = [np.zeros((len(rows), len(classes))) for _ in candidates] if probabilities else None
    for number, (score, estimator, proba) in enumerate(results):
        candidate, fold, _, test = tasks[number]
        scores.append(score)
        if keep:
            fitted[(candidate.name, fold)] = estimator
        if out_of_fold is not None:
            out_of_fold[number // k][test] = proba
        progress.step(f"{candidate.name} fold {fold + 1}/{k}")
    return _Scores([list(scores[i * k:(i + 1) * k]) for i in range(len(candidates))], fitted, out_of_fold,
                   [(np.asarray(train), np.asarray(test)) for train, test in split])


def corrected_standard_error(fold_accuracies: Sequence[float], n_folds: int) -> float:
    """The Nadeau-Bengio corrected standard error of a k-fold mean, the project's standard for
    fold-based accuracies (:func:`cloudsig.learning.metrics.uncertainty.fold_standard_error`); 0
    for a single fold."""
    from cloudsig.learning.metrics.uncertainty import fold_standard_error, test_train_ratio

    if len(fold_accuracies) < 2:
        return 0.0
    return fold_standard_error(list(fold_accuracies), test_train_ratio(n_folds))


def select(
    matrices: Mapping[str, NDArray],
    y: Sequence[Any],
    candidates: Sequence[Candidate],
    *,
    rows: NDArray | None = None,
    folds: int = 5,
    factor: int = 3,
    min_rows: int = 100,
    finalists: int = 3,
    seed: int = 1,
    hyperparameters: Mapping[str, Any] | None = None,
    jobs: int = 1,
    label: str = "recognizer",
    min_members: int | None = None,
    warm_start: bool = True,
    vote: bool = False,
) -> Selection:
    """Choose a candidate on ``rows`` (default every row) by successive halving and the
    one-standard-error rule (module docstring).

    With ``min_members`` set the candidates are halved on their ensemble's size too
    (:func:`member_schedule`, :func:`combined_schedule`): the early rounds score each ensemble
    with ``1/factor`` of its members per round still to come (at least ``min_members``), while
    the rows grow first, so that the last round scores the finalists at their own size on every
    row. Where the rows are too few to halve, every round has every row and the size alone
    grows. The one-standard-error rule then chooses among the finalists as ever. With
    ``warm_start`` each survivor's fold ensembles grow from the previous round's instead of
    being refitted; the scores, and so the choice, are the same either way (:func:`_fold_fit`).
    With ``vote`` the finalists' soft vote is one more finalist, scored on the same folds from
    their out-of-fold probabilities (no fit) and chosen by the same rule: as it fits every
    member's trees, it is chosen only when it beats every one of them by more than a
    standard error.

    Parameters
    ----------
    matrices : mapping
        Each candidate vector's encoded attributes, one row per object (all rows; only ``rows``
        are read).
    y : sequence
        The objects' classes.
    candidates : sequence of Candidate
        The catalog, in its order (ties in simplicity go to the earlier one).
    folds, factor, min_rows, finalists, seed : int
        Folds of every round's cross-validation, the halving factor, the first round's fewest
        rows, the candidates of the last round, the seed of the rows, folds and learners.
    hyperparameters : mapping, optional
        The study's hyperparameter sections, under each candidate's own.
    jobs : int
        Worker processes for the folds (the choice does not depend on it).
    label : str
        The job its progress lines name (``"<label> round 1/3: fit 4/60 done ..."``).
    min_members, warm_start, vote
        Halving on the ensemble's size as well as the rows (its fewest members; None: the rows
        alone), growing the survivors instead of refitting them, and the finalists' soft vote
        as one more finalist (above).
    """
    if not candidates:
        raise ValueError("no candidate to choose from")
    labels = np.asarray(list(y)).astype(str)
    rows = np.arange(len(labels)) if rows is None else np.asarray(rows, dtype=np.int64)
    order = rows[stratified_order(labels[rows], seed)]
    alive = list(candidates)
    row_rounds = halving_schedule(len(rows), len(alive), factor, min_rows, finalists)
    divisors = None if min_members is None else member_schedule(len(alive), factor, finalists)
    schedule = combined_schedule(row_rounds, divisors)
    rounds: list[dict[str, Any]] = []
    grown: dict[tuple[str, int], Any] = {}
    for number, (n_rows, divisor) in enumerate(schedule):
        subset = np.sort(order[:n_rows])
        scored = [with_share(c, divisor, min_members or 1, hyperparameters) for c in alive]
        last = number == len(schedule) - 1
        same_rows_next = not last and schedule[number + 1][0] == n_rows
        result = _cross_validate(matrices, labels, subset, scored, folds, seed, hyperparameters, jobs,
                                 f"{label} round {number + 1}/{len(schedule)}", grown,
                                 keep=warm_start and same_rows_next, probabilities=last)
        grown, means = result.fitted, [float(np.mean(s)) for s in result.accuracies]
        best = int(np.argmax(means))
        LOG.info("round %d of %d: %d candidates on %d rows%s; best %s %.4f", number + 1, len(schedule), len(alive),
                 n_rows, f" with 1/{divisor} of their members" if divisor > 1 else "", alive[best].name, means[best])
        rounds.append({"rows": int(n_rows), **({"size_divisor": int(divisor)} if divisor > 1 else {}),
                       "scores": {c.name: m for c, m in zip(alive, means, strict=True)}})
        if last:
            return _final_choice(matrices, labels, subset, alive, result, rounds, hyperparameters, vote)
        keep = max(finalists, math.ceil(len(alive) / factor))
        ranked = sorted(range(len(alive)), key=lambda i: (-means[i], i))[:keep]
        alive = [alive[i] for i in sorted(ranked)]
        grown = {key: estimator for key, estimator in grown.items() if key[0] in {c.name for c in alive}}
    raise AssertionError("unreachable: the schedule has at least one round")


#: The model name of the finalists' soft vote (:mod:`cloudsig.learning.estimators.soft_vote`).
VOTE_MODEL = "soft_vote"


def vote_vector(vectors: Sequence[str]) -> str:
    """The joined vector a soft vote reads: every part of its members' vectors, once, in order."""
    from cloudsig.catalog.descriptors import JOIN

    return JOIN.join(dict.fromkeys(part for vector in vectors for part in vector.split(JOIN)))


def _final_choice(matrices: Mapping[str, NDArray], labels: NDArray, subset: NDArray, alive: Sequence[Candidate],
                  result: _Scores, rounds: list[dict[str, Any]],
                  hyperparameters: Mapping[str, Any] | None, vote: bool) -> Selection:
    """The one-standard-error choice among the last round's candidates and, with ``vote`` and
    two or more of them, their soft vote scored on the same folds from their out-of-fold
    probabilities (:func:`cloudsig.learning.estimators.soft_vote.cross_fitted_vote`)."""
    from cloudsig.learning.estimators.soft_vote import cross_fitted_vote
    from cloudsig.learning.metrics.paired_tests import corrected_resampled_ttest
    from cloudsig.learning.metrics.uncertainty import test_train_ratio

    classes = np.unique(labels[subset])
    scores = list(result.accuracies)
    attributes = [int(matrices[c.vector].shape[1]) for c in alive]
    sizes = [candidate_size(c, len(classes), hyperparameters) for c in alive]
    names = [c.name for c in alive]
    out_of_fold = dict(zip(names, result.out_of_fold, strict=True))
    summary = None
    if vote and len(alive) >= 2:
        truth = np.searchsorted(classes, labels[subset])
        accuracies, proba, temperatures = cross_fitted_vote(result.out_of_fold, truth, result.folds)
        vector = vote_vector([c.vector for c in alive])
        best = int(np.argmax([np.mean(a) for a in scores]))
        test = corrected_resampled_ttest(accuracies, scores[best], test_train_ratio(len(accuracies)))
        summary = {"candidate": f"{VOTE_MODEL}@{vector}", "vector": vector, "members": list(names),
                   "temperatures": temperatures, "best_member": names[best],
                   "difference_vs_best_member": test.mean_difference, "p_vs_best_member": test.p_value,
                   "difference_ci": [test.ci_low, test.ci_high],
                   "test": "corrected resampled t-test on the same folds"}
        out_of_fold[summary["candidate"]] = proba
        LOG.info("soft vote of the %d finalists: %.4f, %+.4f against the best of them (p %.3f)", len(alive),
                 float(np.mean(accuracies)), test.mean_difference, test.p_value)
        scores.append(accuracies)
        attributes.append(sum(int(matrices[v].shape[1]) for v in dict.fromkeys(c.vector for c in alive)))
        sizes.append(sum(sizes))
        names.append(summary["candidate"])
    chosen = choose_among_finalists(names, scores, attributes, sizes, rounds)
    for entry, candidate in zip(chosen.finalists, alive):
        entry.update(vector=candidate.vector, model=candidate.model)
    if summary is not None:
        chosen.finalists[-1].update(vector=summary["vector"], model=VOTE_MODEL)
    chosen.vote, chosen.out_of_fold, chosen.rows = summary, out_of_fold, subset
    return chosen


def choose_among_finalists(
    names: Sequence[str], scores: Sequence[Sequence[float]], attributes: Sequence[int], sizes: Sequence[int],
    rounds: list[dict[str, Any]] | None = None,
) -> Selection:
    """The one-standard-error choice among the last round's candidates, from their fold
    accuracies (``scores[i]``, the same folds for all): the simplest candidate (fewest trees,
    ``sizes``, :func:`candidate_size`; then fewest ``attributes``; then catalog order) whose
    mean is at least the best mean less the best candidate's corrected standard error."""
    from cloudsig.learning.metrics.uncertainty import one_standard_error_choice

    k = len(scores[0])
    means = [float(np.mean(s)) for s in scores]
    ses = [corrected_standard_error(s, k) for s in scores]
    simplest_first = sorted(range(len(names)), key=lambda i: (sizes[i], attributes[i], i))
    chosen = one_standard_error_choice(means, ses, simplest_first)
    others = sorted((i for i in range(len(names)) if i != chosen), key=lambda i: (-means[i], i))
    finalists = [{"candidate": name, "trees": int(sizes[i]), "attributes": int(attributes[i]), "accuracy": means[i],
                  "accuracy_se": ses[i], "fold_accuracies": list(scores[i])}
                 for i, name in enumerate(names)]
    return Selection(names[chosen], names[others[0]] if others else None, finalists, list(rounds or []), k)


def _chosen_fold_accuracy(matrices: Mapping[str, NDArray], labels: NDArray, train: NDArray, test: NDArray,
                          chosen: Selection, by_name: Mapping[str, Candidate],
                          hyperparameters: Mapping[str, Any] | None, seed: int) -> float:
    """The accuracy on ``test`` of ``chosen``'s choice fitted on ``train``: one candidate, or
    the soft vote of its members with the temperatures the choice fitted."""
    from cloudsig.learning.estimators.temperature import temperature_scaled

    if chosen.vote is None or chosen.chosen != chosen.vote["candidate"]:
        candidate = by_name[chosen.chosen]
        return _fold_accuracy(matrices[candidate.vector], labels, train, test, candidate, hyperparameters, seed)
    classes = np.unique(labels[train])
    total = np.zeros((len(test), len(classes)))
    for name, temperature in zip(chosen.vote["members"], chosen.vote["temperatures"], strict=True):
        member = by_name[name]
        proba = _fold_fit(matrices[member.vector], labels, train, test, member, hyperparameters, seed,
                          classes=classes)[2]
        total += temperature_scaled(proba, temperature)
    return float(np.mean(classes[total.argmax(axis=1)] == labels[test]))


def nested_estimate(
    matrices: Mapping[str, NDArray],
    y: Sequence[Any],
    candidates: Sequence[Candidate],
    *,
    outer_folds: int = 5,
    seed: int = 1,
    jobs: int = 1,
    **selection: Any,
) -> dict[str, Any]:
    """The nested-CV accuracy of the whole selection procedure on these rows.

    Each outer fold runs :func:`select` (with ``selection``'s settings) on the other folds'
    rows only, fits the chosen candidate on them and tests it on the fold. Returns the mean
    accuracy, its corrected standard error and 95 % t interval
    (:func:`cloudsig.learning.metrics.uncertainty.mean_estimate`), each fold's accuracy and choice.
    """
    from cloudsig.learning.model_selection.folds import make_folds
    from cloudsig.progress import Progress

    labels = np.asarray(list(y)).astype(str)
    by_name = {c.name: c for c in candidates}
    fold_results = []
    outer = make_folds(labels, n_folds=outer_folds, seed=seed + 1)[0]
    progress = Progress("recognizer nested estimate", len(outer), "outer fold", logger=LOG)
    for number, (train, test) in enumerate(outer, 1):
        inner = select(matrices, labels, candidates, rows=train, seed=seed, jobs=jobs,
                       label=f"recognizer outer fold {number}/{len(outer)}", **selection)
        accuracy = _chosen_fold_accuracy(matrices, labels, train, test, inner, by_name,
                                         selection.get("hyperparameters"), seed)
        fold_results.append({"accuracy": accuracy, "chosen": inner.chosen, "test_rows": int(len(test))})
        progress.step(f"chose {inner.chosen}, {accuracy:.4f} on its {len(test)} held-out rows")
    from cloudsig.learning.metrics.uncertainty import mean_estimate, test_train_ratio

    estimate = mean_estimate([f["accuracy"] for f in fold_results], test_train_ratio(outer_folds))
    return {"accuracy": estimate.mean, "accuracy_se": estimate.standard_error,
            "accuracy_ci_low": max(0.0, estimate.ci_low), "accuracy_ci_high": min(1.0, estimate.ci_high),
            "outer_folds": int(outer_folds),
            "se_method": f"corrected resampled (Nadeau-Bengio) over {outer_folds} outer folds",
            "folds": fold_results}
