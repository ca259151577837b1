"""Weka 3.6's RandomTree and RandomForest (cloudsig.learning.estimators.random_tree, Section 5.2.1).

With K = M attributes per node and no bootstrap nothing random is left, so the tree must be
Weka's own, line for line as Weka prints it, and predict what Weka predicts. The test runs real
Weka on a small ARFF (skipped, with what to install, where Weka is missing). The rules that
matter with fewer attributes (drawing on until an attribute has gain, the minimum leaf weight,
pure nodes) are checked on hand-built cases.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from cloudsig.learning.estimators.random_forest import WekaRandomForest
from cloudsig.learning.estimators.random_tree import RandomTree, weka_k_value

WEKA_JAR = Path("/usr/share/java/weka.jar")
needs_weka = pytest.mark.skipif(not WEKA_JAR.is_file(),
                                reason="Weka is not installed (apt-get install default-jre-headless weka)")


def _dataset(seed: int, n: int = 90, nominal: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Noisy three-class data with many tied values (one decimal), optionally a nominal column."""
    rng = np.random.default_rng(seed)
    X = np.round(rng.normal(size=(n, 5)), 1)
    y = np.where(X[:, 0] + 0.5 * X[:, 1] > 0.3, "a", np.where(X[:, 2] > 0, "b", "c"))
    noisy = rng.random(n) < 0.15
    y[noisy] = rng.choice(["a", "b", "c"], noisy.sum())
    if nominal:
        X[:, 4] = rng.integers(0, 3, n)
        y[X[:, 4] == 2] = "c"
    return X, y


def _write_arff(path: Path, X: np.ndarray, y: np.ndarray, nominal: bool) -> None:
    header = ["@RELATION t", ""]
    for j in range(X.shape[1]):
        header.append(f"@ATTRIBUTE x{j} {{0,1,2}}" if nominal and j == 4 else f"@ATTRIBUTE x{j} NUMERIC")
    header += ["@ATTRIBUTE class {a,b,c}", "", "@DATA"]
    rows = [",".join([str(int(v)) if nominal and j == 4 else repr(float(v)) for j, v in enumerate(r)] + [c])
            for r, c in zip(X, y)]
    path.write_text("\n".join(header + rows) + "\n")


def _weka(*arguments: str) -> str:
    result = subprocess.run(["java", "-cp", str(WEKA_JAR), "weka.classifiers.trees.RandomTree", *arguments],
                            capture_output=True, text=True, timeout=120, check=True)
    return result.stdout


def _weka_tree_text(output: str) -> str:
    """The tree of ``RandomTree.toString`` (between its heading and "Size of the tree")."""
    body = output.split("RandomTree\n==========\n", 1)[1].split("\nSize of the tree", 1)[0]
    return body.rstrip("\n")


def _weka_predictions(output: str) -> list[str]:
    return re.findall(r"^\s*\d+\s+\d+:\S+\s+\d+:(\S+)", output, flags=re.MULTILINE)


@needs_weka
@pytest.mark.parametrize("seed, min_num, nominal", [(1, 1, False), (2, 1, False), (3, 2, False), (4, 1, True)])
def test_the_tree_is_wekas_tree(tmp_path, seed, min_num, nominal):
    X, y = _dataset(seed, nominal=nominal)
    train, test = tmp_path / "train.arff", tmp_path / "test.arff"
    _write_arff(train, X[:60], y[:60], nominal)
    _write_arff(test, X[60:], y[60:], nominal)
    options = ["-K", "5", "-M", str(min_num), "-S", "1"]
    weka_tree = _weka_tree_text(_weka(*options, "-t", str(train), "-no-cv"))
    weka_predicted = _weka_predictions(_weka(*options, "-t", str(train), "-T", str(test), "-i", "-p", "0"))

    ours = RandomTree(k_value=5, min_num=min_num, nominal_features=[4] if nominal else None,
                      nominal_values=[3] if nominal else None, random_state=0).fit(X[:60], y[:60])
    assert ours.to_weka_text().strip("\n") == weka_tree.strip("\n")
    assert list(ours.predict(X[60:])) == weka_predicted
    assert ours.node_count == int(re.search(r"Size of the tree : (\d+)",
                                              _weka(*options, "-t", str(train), "-no-cv")).group(1))


def test_the_drawing_goes_on_until_an_attribute_has_gain():
    """K = 1 among four constant columns and one informative one: Weka's tree splits on the
    informative one at every seed (scikit-learn's forest, which stops after K, would make a
    leaf whenever its one draw is a constant column)."""
    rng = np.random.default_rng(0)
    informative = rng.normal(size=40)
    X = np.column_stack([np.zeros(40), np.ones(40), informative, np.full(40, 2.0), np.zeros(40)])
    y = (informative > 0).astype(int)
    for seed in range(20):
        tree = RandomTree(k_value=1, random_state=seed).fit(X, y)
        assert tree.feature_[0] == 2
        assert tree.score(X, y) == 1.0


def test_gain_split_point_and_leaf_by_hand():
    """Four points, classes 0 0 1 1 at x = 1 2 3 4: one split at the midpoint 2.5, two pure
    leaves holding their class weights."""
    X = np.array([[1.0], [2.0], [3.0], [4.0]])
    tree = RandomTree(k_value=1).fit(X, [0, 0, 1, 1])
    assert tree.feature_[0] == 0 and tree.threshold_[0] == pytest.approx(2.5)
    assert tree.node_count == 3
    leaves = tree.feature_ < 0
    assert sorted(map(tuple, tree.distribution_[leaves])) == [(0.0, 2.0), (2.0, 0.0)]
    assert tree.predict_proba([[0.0], [9.0]]).tolist() == [[1.0, 0.0], [0.0, 1.0]]


def test_min_num_makes_a_leaf_below_twice_its_weight():
    """Weka's ``-M``: a node of total weight below 2 * min_num is not split."""
    X = np.array([[1.0], [2.0], [3.0]])
    assert RandomTree(k_value=1, min_num=1).fit(X, [0, 1, 1]).node_count > 1
    assert RandomTree(k_value=1, min_num=2).fit(X, [0, 1, 1]).node_count == 1


def test_weights_count_as_duplicates():
    X, y = _dataset(5, n=50)
    counts = np.random.default_rng(1).integers(1, 4, len(y))
    weighted = RandomTree(k_value=5).fit(X, y, sample_weight=counts)
    repeated = RandomTree(k_value=5).fit(np.repeat(X, counts, axis=0), np.repeat(y, counts))
    assert weighted.to_weka_text() == repeated.to_weka_text()


def test_k_value_is_wekas_log2_rule():
    assert [weka_k_value(m) for m in (1, 2, 7, 8, 203, 263)] == [1, 2, 3, 4, 8, 9]


def test_forest_is_reproducible_and_learns():
    X, y = _dataset(6, n=200)
    a = WekaRandomForest(n_estimators=10, random_state=3).fit(X[:150], y[:150])
    b = WekaRandomForest(n_estimators=10, random_state=3).fit(X[:150], y[:150])
    assert np.array_equal(a.predict_proba(X[150:]), b.predict_proba(X[150:]))
    assert a.k_ == weka_k_value(5)
    assert np.allclose(a.predict_proba(X[150:]).sum(axis=1), 1.0)
    majority = max(np.mean(y[150:] == c) for c in "abc")
    assert a.score(X[150:], y[150:]) > majority
