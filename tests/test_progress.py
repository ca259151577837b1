"""Progress lines of long jobs (cloudsig.progress): the time-left arithmetic, the line, the
edge cases, the recognizer's lines, the rule scripts' logging, and a running job's log read
before the job ends."""

from __future__ import annotations

import io
import logging
import re
import subprocess
import sys
import time
import uuid

import numpy as np
import pandas as pd
import pytest

from cloudsig.progress import Progress, Tick, duration, progress_text


def fake_clock(*readings: float):
    """A clock that reads ``readings`` in turn (the first is the job's start)."""
    values = iter(readings)
    return lambda: next(values)


def test_the_time_left_is_the_mean_unit_time_times_the_units_left():
    lines: list[str] = []
    clock = fake_clock(100.0, 110.0, 130.0, 160.0, 200.0)
    progress = Progress("model_run tree@v", 4, "fold", report=lines.append, clock=clock)
    ticks = []
    for _ in range(4):
        progress.step()
        ticks.append(progress.done)
    assert lines == [
        "model_run tree@v: fold 1/4 done, 10 s elapsed, ~30 s left",  # 10 s a fold, 3 to go
        "model_run tree@v: fold 2/4 done, 30 s elapsed, ~30 s left",  # 15 s a fold, 2 to go
        "model_run tree@v: fold 3/4 done, 1 min 00 s elapsed, ~20 s left",  # 20 s a fold, 1 to go
        "model_run tree@v: fold 4/4 done, 1 min 40 s elapsed, ~0 s left",
    ]
    assert ticks == [1, 2, 3, 4]


def test_tick_counts_without_reporting():
    lines: list[str] = []
    progress = Progress("job", 3, report=lines.append, clock=fake_clock(0.0, 6.0))
    assert progress.tick() == Tick(done=1, total=3, elapsed_s=6.0, left_s=12.0)
    assert lines == []


def test_a_note_reports_work_inside_a_unit_without_counting_it():
    lines: list[str] = []
    progress = Progress("model_run mlp@v", 2, "fit", report=lines.append, clock=fake_clock(0.0, 75.0, 80.0))
    assert progress.note("networks 8/10 of this step trained") == (
        "model_run mlp@v: networks 8/10 of this step trained, 1 min 15 s elapsed")
    progress.step()
    assert progress.done == 1 and lines[-1] == "model_run mlp@v: fit 1/2 done, 1 min 20 s elapsed, ~1 min 20 s left"


def test_the_line_format():
    tick = Tick(done=3, total=10, elapsed_s=41.2, left_s=55.4)
    assert progress_text("model_run boosting_mlp@fourier_polynomial", "fold", tick) == (
        "model_run boosting_mlp@fourier_polynomial: fold 3/10 done, 41 s elapsed, ~55 s left")
    assert progress_text("impact_analysis without tree@v", "group", tick, "D2: accuracy 0.8100") == (
        "impact_analysis without tree@v: group 3/10 done (D2: accuracy 0.8100), 41 s elapsed, ~55 s left")


@pytest.mark.parametrize(("seconds", "text"), [
    (0.0, "0 s"), (0.4, "0 s"), (59.4, "59 s"), (60.0, "1 min 00 s"), (125.0, "2 min 05 s"),
    (3599.4, "59 min 59 s"), (3725.0, "1 h 02 min"), (-1.0, "0 s"),
])
def test_durations(seconds, text):
    assert duration(seconds) == text


def test_a_job_of_no_units_reports_nothing_and_one_of_one_unit_reports_once():
    lines: list[str] = []
    Progress("empty", 0, report=lines.append, clock=fake_clock(0.0))
    assert lines == []
    one = Progress("single", 1, "group", report=lines.append, clock=fake_clock(0.0, 2.0))
    one.step("only")
    assert lines == ["single: group 1/1 done (only), 2 s elapsed, ~0 s left"]


def test_more_units_than_announced_never_give_a_negative_time_left():
    progress = Progress("job", 1, clock=fake_clock(0.0, 1.0, 2.0))
    progress.tick()
    assert progress.tick().left_s == 0.0


def test_a_negative_total_is_refused():
    with pytest.raises(ValueError, match="at least 0"):
        Progress("job", -1)


def test_lines_go_to_the_progress_logger_at_info(caplog):
    with caplog.at_level(logging.INFO, logger="cloudsig.progress"):
        line = Progress("job", 2, "fit", clock=fake_clock(0.0, 1.0)).step("fold 1/2")
    records = [(r.name, r.levelno, r.getMessage()) for r in caplog.records]
    assert records == [("cloudsig.progress", logging.INFO, line)]


def test_the_recognizer_reports_each_fit_of_a_round_and_each_outer_fold(caplog):
    from cloudsig.learning.model_selection.selection import Candidate, nested_estimate

    rng = np.random.default_rng(0)
    labels = np.repeat(["a", "b"], 12)
    matrices = {"v": rng.normal(size=(24, 2)) + (labels == "b")[:, None] * 3.0}
    candidates = [Candidate("forest@v", "v", "forest", {"forest": {"n_estimators": 5}})]
    with caplog.at_level(logging.INFO, logger="cloudsig.recognizer"):
        nested_estimate(matrices, labels, candidates, outer_folds=2, seed=1, folds=2, min_rows=4, finalists=1)
    messages = [r.getMessage() for r in caplog.records]
    fits = [m for m in messages if m.startswith("recognizer outer fold 1/2 round 1/1: fit")]
    assert [m.split(" done")[0][-3:] for m in fits] == ["1/2", "2/2"]
    assert "(forest@v fold 2/2)" in fits[1] and fits[1].endswith("~0 s left")
    outer = [m for m in messages if m.startswith("recognizer nested estimate: outer fold")]
    assert len(outer) == 2
    assert re.search(r"outer fold 2/2 done \(chose forest@v, [01]\.\d{4} on its 12 held-out rows\)", outer[1])


@pytest.fixture()
def cloudsig_logger():
    """The ``cloudsig`` logger as it was, after a test routes it."""
    logger = logging.getLogger("cloudsig")
    saved = (list(logger.handlers), logger.level, logger.propagate)
    yield logger
    logger.handlers[:], logger.level, logger.propagate = saved[0], saved[1], saved[2]


def test_the_rule_glue_routes_progress_lines_to_the_log(repo_root, monkeypatch, cloudsig_logger, caplog):
    monkeypatch.syspath_prepend(str(repo_root / "workflow/scripts"))
    import _glue

    log = io.StringIO()
    _glue.route_cloudsig_logging(log)
    Progress("model_run tree@v", 2, "fit", clock=fake_clock(0.0, 1.0)).step("fold 1/2")
    assert log.getvalue().endswith(" model_run tree@v: fit 1/2 done (fold 1/2), 1 s elapsed, ~1 s left\n")
    assert not caplog.records  # not also on to the root logger's handlers


#: A model_run job through the rule scripts' glue: 10-fold CV of an MLP on a synthetic matrix,
#: its progress in the rule's log (the ``snakemake`` object is a stand-in with the log path).
RUNNING_JOB = """
import sys, types
sys.path.insert(0, sys.argv[2])
import numpy as np, pandas as pd
from _glue import run

def main(snakemake):
    from cloudsig.learning.model_selection.evaluation import run_model

    rng = np.random.default_rng(0)
    y = np.repeat(np.arange(6), 20)
    columns = [f"D2.fourier.a{i}" for i in range(12)]
    frame = pd.DataFrame(rng.normal(size=(6, 12))[y] + rng.normal(size=(len(y), 12)), columns=columns)
    frame.insert(0, "split", "train")
    frame.insert(0, "label", [f"c{k}" for k in y])
    frame.insert(0, "object_id", [f"o{i:03d}" for i in range(len(y))])
    run_model(frame, "mlp", {"mlp": {"epochs": 1500}}, {"folds": 10, "seed": 1},
              progress_label="model_run mlp@fourier_polynomial")

run(types.SimpleNamespace(log=[sys.argv[1]], rule="model_run"), main)
"""

FOLD_LINE = re.compile(r"model_run mlp@fourier_polynomial: fit (\d+)/11 done \(fold (\d+)/10\), "
                       r"\d+ s elapsed, ~\d+( min \d\d)? s left$")
#: The folds' networks train together (8 to a stack): the first stack's line comes mid-job.
PASS_LINE = re.compile(r"model_run mlp@fourier_polynomial: networks (\d+)/10 of this step trained, "
                       r"\d+ s elapsed$")


def test_a_running_jobs_log_shows_its_networks_folds_and_the_time_left_before_it_ends(repo_root, tmp_path):
    log = tmp_path / f"model_run-{uuid.uuid4().hex[:6]}.log"
    scripts = str(repo_root / "workflow/scripts")
    job = subprocess.Popen([sys.executable, "-c", RUNNING_JOB, str(log), scripts], cwd=repo_root)
    seen, running = None, False
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and job.poll() is None:
            text = log.read_text(encoding="utf-8") if log.exists() else ""
            pass_lines = [m for m in map(PASS_LINE.search, text.splitlines()) if m]
            if pass_lines:
                seen, running = pass_lines[0], job.poll() is None
                break
            time.sleep(0.02)
        assert job.wait(timeout=120) == 0, log.read_text(encoding="utf-8")
    finally:
        if job.poll() is None:
            job.kill()
    assert seen is not None, "no line of the folds' networks while the job ran"
    assert running, "the networks' line came only when the job ended"
    assert int(seen.group(1)) < 10
    text = log.read_text(encoding="utf-8").splitlines()
    folds = [m for m in map(FOLD_LINE.search, text) if m]
    assert [(int(m.group(1)), int(m.group(2))) for m in folds] == [(i + 2, i + 1) for i in range(10)]
    last = text[-1]
    assert "model_run mlp@fourier_polynomial: fit 11/11 done (fold 10/10), " in last
    assert last.endswith(" elapsed, ~0 s left")


def _small_matrix() -> pd.DataFrame:
    rng = np.random.default_rng(1)
    columns = ["symmetry", "D1.fourier.a0", "A1.fourier.a0", "D2.fourier.a0", "poly.p00"]
    frame = pd.DataFrame(rng.normal(size=(16, len(columns))), columns=columns)
    frame.insert(0, "split", "train")
    frame.insert(0, "label", np.repeat(["a", "b"], 8))
    frame.insert(0, "object_id", [f"o{i:02d}" for i in range(16)])
    return frame


def test_the_stacking_base_layer_reports_each_split(caplog):
    from cloudsig.learning.model_selection.evaluation import compute_base_layers

    with caplog.at_level(logging.INFO, logger="cloudsig.progress"):
        compute_base_layers(_small_matrix(), {"stacking": {"cv_folds": 2}, "mlp": {"epochs": 5},
                                              "forest": {"n_estimators": 3}}, {"folds": 2, "seed": 1},
                            progress_label="stacking_base_layer v")
    lines = [r.getMessage().split(",")[0] for r in caplog.records]
    assert [line for line in lines if " split " in line] == [
        "stacking_base_layer v: split 1/3 done (all 16 training rows)",
        "stacking_base_layer v: split 2/3 done (fold 1/2)",
        "stacking_base_layer v: split 3/3 done (fold 2/2)",
    ]
    # the networks of a step train together, and each stacked pass is noted before its splits end:
    # the full fit's 1 network on 16 rows and 2 on 8 (its inner folds), then the folds' 2 + 4
    assert [line.split(": ")[1] for line in lines if "networks" in line] == [
        "networks 1/3 of this step trained", "networks 3/3 of this step trained",
        "networks 2/6 of this step trained", "networks 6/6 of this step trained"]
    assert lines.index("stacking_base_layer v: networks 6/6 of this step trained") < lines.index(
        "stacking_base_layer v: split 2/3 done (fold 1/2)")


def test_the_impact_analysis_reports_each_group_and_its_fits(caplog, tmp_path):
    import json

    from cloudsig.learning.study import impact_analysis

    _small_matrix().to_parquet(tmp_path / "matrix.parquet", index=False)
    (tmp_path / "best.json").write_text(json.dumps({"best": {"v": {"model": "tree", "accuracy": 0.5,
                                                                    "weighted_roc_auc": 0.5}}}))
    with caplog.at_level(logging.INFO, logger="cloudsig.progress"):
        impact_analysis(tmp_path / "matrix.parquet", tmp_path / "best.json", "v", "subtraction",
                        ["distance", "angle"], {}, {"cv": {"folds": 2}}, 1, 1, tmp_path / "table.csv",
                        tmp_path / "details.json")
    messages = [r.getMessage().split(",")[0] for r in caplog.records]
    fits = ((1, "all 16 training rows"), (2, "fold 1/2"), (3, "fold 2/2"))
    assert messages[:3] == [f"impact_analysis subtraction tree@v group distance: fit {k}/3 done ({where})"
                            for k, where in fits]
    groups = [m for m in messages if m.startswith("impact_analysis subtraction tree@v: group")]
    assert [g.split(" (")[0] for g in groups] == ["impact_analysis subtraction tree@v: group 1/2 done",
                                                 "impact_analysis subtraction tree@v: group 2/2 done"]
    assert groups[1].startswith("impact_analysis subtraction tree@v: group 2/2 done (angle: accuracy ")
