"""Independent fits in lockstep, so that their networks train together (Section 5.2).

The study trains hundreds of independent networks: the folds of one cross-validation, the ten
members of a bag, the inner cross-validation of stacking's base layer. A network of the
dissertation's size is a few small matrix products per mini-batch, and alone it pays numpy's
per-call cost on every one. Trained side by side in one stacked pass
(:func:`cloudsig.learning.estimators.mlp.train_networks`) it pays that cost once per stack, with
the same weights to the bit.

A fit that can wait for its networks is written as a *step generator*: it fits what it needs,
then ``yield`` s; when it resumes, every network it fitted before the ``yield`` is trained.
:func:`drive` runs a step generator and trains the networks of each step in stacked passes;
:func:`in_lockstep` advances several step generators one step each per round, so that the
networks of all of them share a pass; :func:`fit_steps` makes any estimator's fit a step
generator. Boosting is sequential within one model, but the boosted networks of ten folds step
together, round by round.

Outside :func:`drive` nothing is deferred: ``fit`` trains at once, as always.
"""

from __future__ import annotations

from collections.abc import Callable, Generator, Iterator, Sequence
from contextlib import contextmanager
from typing import Any, TypeVar

from sklearn.base import BaseEstimator
from sklearn.ensemble import BaggingClassifier
from sklearn.pipeline import Pipeline

from cloudsig.learning.estimators.mlp import _DEFERRED, MAX_STACK, SigmoidMLP, train_networks

__all__ = ["Steps", "contains_network", "drive", "fit_steps", "fit_together", "in_lockstep", "training_at_once"]

T = TypeVar("T")

#: A fit written as steps: each ``yield`` ends a step, and resumes with its networks trained.
Steps = Generator[None, None, T]


def drive(steps: Steps[T], max_stack: int = MAX_STACK,
          on_trained: Callable[[int, int], None] | None = None) -> T:
    """Run a step generator to its end; before each step resumes, train its networks together.

    After each stacked pass ``on_trained(done, total)`` receives the networks of the step
    trained so far and their count (:func:`~cloudsig.learning.estimators.mlp.train_networks`).
    """
    while True:
        pending: list[Any] = []
        token = _DEFERRED.set(pending)
        try:
            next(steps)
            ended, value = False, None
        except StopIteration as end:
            ended, value = True, end.value
        finally:
            _DEFERRED.reset(token)
        train_networks(pending, max_stack, on_trained)
        if ended:
            return value


def in_lockstep(all_steps: Sequence[Steps[Any]],
                on_finished: Callable[[int], None] | None = None) -> Steps[list[Any]]:
    """One step generator that advances each of ``all_steps`` by one step per round.

    Returns their values in order once all have ended. ``on_finished(i)`` is called when
    generator ``i`` has ended and its last networks are trained.
    """
    results: list[Any] = [None] * len(all_steps)
    active = list(enumerate(all_steps))
    while active:
        finished, still = [], []
        for i, steps in active:
            try:
                next(steps)
                still.append((i, steps))
            except StopIteration as end:
                results[i] = end.value
                finished.append(i)
        yield  # the networks of this round train here, the finished ones' last ones included
        for i in finished:
            if on_finished is not None:
                on_finished(i)
        active = still
    return results


@contextmanager
def training_at_once() -> Iterator[None]:
    """Within the block every network trains in its own ``fit``, even inside :func:`drive`:
    for code that predicts from a network it has just fitted without yielding first."""
    token = _DEFERRED.set(None)
    try:
        yield
    finally:
        _DEFERRED.reset(token)


def fit_steps(estimator: BaseEstimator, X: Any, y: Any, **fit_params: Any) -> Steps[BaseEstimator]:
    """``estimator.fit(X, y)`` as a step generator; returns the fitted estimator.

    An estimator with its own ``fit_steps`` (boosting) steps through it. One whose ``fit`` never
    predicts from a network it fits (a network, a pipeline ending in one, bagging, anything
    without a network) fits with its networks deferred and yields once. Anything else (such as
    scikit-learn's stacking, which predicts inside ``fit``) trains its networks at once.
    """
    own_steps = getattr(estimator, "fit_steps", None)
    if own_steps is not None:
        return (yield from own_steps(X, y, **fit_params))
    if _fit_waits_for_networks(estimator):
        estimator.fit(X, y, **fit_params)
        yield
        return estimator
    with training_at_once():
        estimator.fit(X, y, **fit_params)
    return estimator


def fit_together(jobs: Sequence[tuple[BaseEstimator, Any, Any]], max_stack: int = MAX_STACK,
                 on_finished: Callable[[int], None] | None = None,
                 on_trained: Callable[[int, int], None] | None = None) -> list[BaseEstimator]:
    """Fit independent ``(estimator, X, y)`` jobs, their networks trained in stacked passes.

    Every estimator ends as its own ``fit(X, y)`` would leave it.
    """
    return drive(in_lockstep([fit_steps(est, X, y) for est, X, y in jobs], on_finished),
                 max_stack, on_trained)


def _fit_waits_for_networks(estimator: Any) -> bool:
    """Whether ``estimator.fit`` makes no prediction from a network it fitted itself."""
    if isinstance(estimator, SigmoidMLP) or not contains_network(estimator):
        return True
    if isinstance(estimator, Pipeline):
        *head, (_, last) = estimator.steps
        return not any(contains_network(step) for _, step in head) and _fit_waits_for_networks(last)
    if isinstance(estimator, BaggingClassifier):
        return not estimator.oob_score and _fit_waits_for_networks(estimator.estimator)
    return False


def contains_network(estimator: Any) -> bool:
    """Whether ``estimator`` is or holds a :class:`SigmoidMLP` (nested parameters included)."""
    if isinstance(estimator, SigmoidMLP):
        return True
    if not hasattr(estimator, "get_params"):
        return False
    return any(isinstance(v, SigmoidMLP) for v in estimator.get_params(deep=True).values())
