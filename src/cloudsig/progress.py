"""Progress of a long job as one log line per finished unit, with the time left.

A model run, a recognizer's halving round or an impact analysis can compute for many minutes;
without a line per unit of work its log stays empty and nobody can tell a slow job from a hung
one. :class:`Progress` counts the units (folds, fits, groups, settings) of one job and, after
each, reports::

    model_run boosting_mlp@fourier_polynomial: fit 3/11 done (fold 2/10), 41 s elapsed, ~2 min 10 s left

The time left is the mean time of the units done so far times the units still to do: units of
one job cost about the same (folds of one model, candidates of one round), and a mean needs no
tuning. The line goes to the ``cloudsig.progress`` logger at INFO (the workflow's rule scripts
route ``cloudsig`` loggers to the rule's log file, one flushed line each) or to a callback.

Progress is a side channel: it reads a clock and nothing else, so a job's random draws, order of
work and outputs are those of a job without it. Ground floor: standard library only.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["LOG", "Progress", "Tick", "duration", "progress_text"]

#: Where :class:`Progress` reports unless given a logger or a callback.
LOG = logging.getLogger("cloudsig.progress")


def duration(seconds: float) -> str:
    """``"41 s"``, ``"2 min 05 s"`` or ``"1 h 02 min"``: seconds rounded to the unit shown."""
    total = max(0, round(seconds))
    if total < 60:
        return f"{total} s"
    if total < 3600:
        minutes, secs = divmod(total, 60)
        return f"{minutes} min {secs:02d} s"
    hours, minutes = divmod(round(total / 60), 60)
    return f"{hours} h {minutes:02d} min"


@dataclass(frozen=True)
class Tick:
    """Where a job stands after a unit: units ``done`` of ``total``, seconds since the start
    and the estimated seconds left (``mean seconds per unit x units left``; 0 when none is left)."""

    done: int
    total: int
    elapsed_s: float
    left_s: float


def progress_text(label: str, unit: str, tick: Tick, detail: str = "") -> str:
    """``"<label>: <unit> <done>/<total> done (<detail>), <elapsed> elapsed, ~<left> left"``;
    the parenthesis only with a ``detail``."""
    what = f" ({detail})" if detail else ""
    return (f"{label}: {unit} {tick.done}/{tick.total} done{what}, {duration(tick.elapsed_s)} elapsed, "
            f"~{duration(tick.left_s)} left")


class Progress:
    """Counts the ``total`` units of the job ``label`` and reports a line after each.

    Parameters
    ----------
    label : str
        The job, as a reader of the log knows it (``"model_run tree@fourier_polynomial"``).
    total : int
        The units the job will do (0 is allowed: a job with nothing to do reports nothing).
    unit : str
        What one unit is (``"fold"``, ``"fit"``, ``"group"``), as the line names it.
    report : callable, optional
        Receives each line instead of ``logger``.
    logger : logging.Logger, optional
        Where lines go at INFO when there is no ``report``; default :data:`LOG`.
    clock : callable
        Seconds as a float; :func:`time.perf_counter` unless a test fakes it. The job's
        start is when the :class:`Progress` is made.
    """

    def __init__(self, label: str, total: int, unit: str = "step", *,
                 report: Callable[[str], None] | None = None, logger: logging.Logger | None = None,
                 clock: Callable[[], float] = time.perf_counter) -> None:
        if total < 0:
            raise ValueError(f"a job has at least 0 units, got {total}")
        self.label = label
        self.total = int(total)
        self.unit = unit
        self.done = 0
        self._report = report
        self._logger = logger if logger is not None else LOG
        self._clock = clock
        self._start = clock()

    def tick(self) -> Tick:
        """Count one unit done and return where the job stands (reports nothing)."""
        self.done += 1
        elapsed = self._clock() - self._start
        left = max(self.total - self.done, 0)
        return Tick(self.done, self.total, elapsed, elapsed / self.done * left)

    def note(self, detail: str) -> str:
        """Report ``"<label>: <detail>, <elapsed> elapsed"`` without counting a unit: for work
        inside a unit (a stacked pass of networks); returns the line."""
        line = f"{self.label}: {detail}, {duration(self._clock() - self._start)} elapsed"
        self._emit(line)
        return line

    def _emit(self, line: str) -> None:
        if self._report is not None:
            self._report(line)
        else:
            self._logger.info("%s", line)

    def step(self, detail: str = "") -> str:
        """Count one unit done and report its line (:func:`progress_text`); returns the line."""
        line = progress_text(self.label, self.unit, self.tick(), detail)
        self._emit(line)
        return line
