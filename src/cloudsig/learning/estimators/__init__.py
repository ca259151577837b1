"""The learners the dissertation ran in Weka, re-implemented (Section 5.2).

- :mod:`.j48`: unpruned J48 (a scikit-learn tree with J48's collapse step);
- :mod:`.random_tree`, :mod:`.random_forest`: Weka 3.6's RandomTree and RandomForest, with
  :mod:`.tree_inputs` (their checked inputs), :mod:`.contingency` (Weka's entropies of a
  split, also the information gain's ``x ln x``) and ``_split_search`` (the tree's split search);
- :mod:`.mlp`: the MultilayerPerceptron's one-hidden-layer sigmoid network, trained alone or
  with others of its shape in stacked passes;
- :mod:`.lockstep`: independent fits stepped together, so that their networks train in those
  stacked passes (CV folds, bags, boosting rounds, stacking's inner CV);
- :mod:`.boosting`: Weka's AdaBoost.M1;
- :mod:`.stacking`: stacking's base layer, shared by the three stacking models;
- :mod:`.weka_folds`: Java's generator and Weka's stratified folds (Stacking's ``-X``).

Nothing here imports the rest of :mod:`cloudsig.learning`.
"""
