"""benchmarks/select_recognizer.py chooses by evidence: the one-standard-error rule over
candidates cross-validated on the same folds, each with its SE, and a paired test against the
dissertation's faithful setting."""

from __future__ import annotations

import importlib.util

import numpy as np
import pandas as pd
import pytest


@pytest.fixture(scope="module")
def select(repo_root):
    spec = importlib.util.spec_from_file_location("select_recognizer", repo_root / "benchmarks/select_recognizer.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _row(name: str, folds: np.ndarray) -> dict:
    ratio = 1 / 9
    se = float(np.sqrt((1 / len(folds) + ratio) * np.var(folds, ddof=1)))
    mean = float(np.mean(folds))
    return {"candidate": name, "accuracy": mean, "accuracy_se": se, "accuracy_ci_low": mean - 2.26 * se,
            "accuracy_ci_high": mean + 2.26 * se, "fold_accuracies": [float(v) for v in folds],
            "test_train_ratio": ratio}


def test_simplicity_is_the_number_of_members(select):
    assert select.members("forest_10") == 10 and select.members("gradient_boosting_300") == 300
    names = ["forest_500", "gradient_boosting_100", "bagging_tree_10", "forest_10"]
    assert [names[i] for i in select.simplicity_order(names)] == [
        "bagging_tree_10", "forest_10", "gradient_boosting_100", "forest_500"]
    assert set(select.FAITHFUL) <= set(select.CANDIDATES)


def test_a_bigger_number_within_one_se_does_not_win_and_the_verdict_says_nothing_beats_the_faithful(select):
    rng = np.random.default_rng(0)
    base = 0.6 + rng.normal(scale=0.05, size=10)
    noise = rng.normal(scale=0.03, size=10)
    rows = [_row("forest_10", base), _row("forest_500", base + 0.01 + noise - noise.mean())]
    result = select.choose(rows)
    assert rows[1]["accuracy"] > rows[0]["accuracy"]
    assert result["best"] == "forest_500" and result["chosen"] == "forest_10" and result["faithful"] == "forest_10"
    assert result["better_than_faithful"] == []
    assert "no candidate beats the dissertation's faithful setting (forest_10" in result["verdict"]
    assert rows[0]["vs_faithful"] is None and rows[1]["vs_faithful"]["p_value"] > 0.05
    shown = select.table(rows)
    assert {"se", "ci_95", "delta_vs_faithful", "p_vs_faithful", "chosen"} <= set(shown.columns)
    assert list(shown["chosen"]) == ["yes", ""]


def test_a_clear_gain_is_chosen_and_tested_against_the_best_faithful_candidate(select):
    rng = np.random.default_rng(1)
    base = 0.6 + rng.normal(scale=0.05, size=10)
    rows = [_row("bagging_tree_10", base), _row("forest_10", base - 0.02 + rng.normal(scale=0.01, size=10)),
            _row("gradient_boosting_300", base + 0.15 + rng.normal(scale=0.01, size=10))]
    result = select.choose(rows)
    assert result["faithful"] == "bagging_tree_10"  # the better of the two faithful candidates
    assert result["chosen"] == "gradient_boosting_300" == result["best"]
    assert result["better_than_faithful"] == ["gradient_boosting_300"]
    assert "better than the faithful bagging_tree_10 at α = 0.05: gradient_boosting_300." in result["verdict"]
    named = select.choose(rows, faithful="forest_10")
    assert named["faithful"] == "forest_10" and rows[0]["vs_faithful"] is not None
    with pytest.raises(ValueError, match="not cross-validated"):
        select.choose(rows, faithful="forest_500")


def test_the_script_runs_every_candidate_on_the_same_repeated_folds(select, tmp_path, capsys):
    rng = np.random.default_rng(2)
    y = np.repeat(np.arange(3), 12)
    frame = pd.DataFrame(rng.normal(scale=1.5, size=(3, 4))[y] + rng.normal(size=(36, 4)),
                         columns=[f"D1.fourier.a{i}" for i in range(4)])
    frame.insert(0, "split", "all")
    frame.insert(0, "label", [f"c{c}" for c in y])
    frame.insert(0, "object_id", [f"o{i:02d}" for i in range(36)])
    path = tmp_path / "m.parquet"
    frame.to_parquet(path)
    rows = select.main([str(path), "--all-rows", "--folds", "3", "--repeats", "2",
                        "--candidates", "forest_10", "forest_100"])
    assert [len(row["fold_accuracies"]) for row in rows] == [6, 6]
    assert all(row["accuracy_se"] > 0 for row in rows)
    assert rows[1]["vs_faithful"]["n"] == 6 and sum(row["chosen"] for row in rows) == 1
    out = capsys.readouterr().out
    assert "one-SE pick:" in out and "3 x 2 folds" in out
