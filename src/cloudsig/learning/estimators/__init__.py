"""The learners the dissertation ran in Weka, re-implemented (Section 5.2).

- :mod:`.j48`: unpruned J48 (a scikit-learn tree with J48's collapse step);
- :mod:`.random_tree`, :mod:`.random_forest`: Weka 3.6's RandomTree and RandomForest;
- :mod:`.mlp`: the MultilayerPerceptron's one-hidden-layer sigmoid network;
- :mod:`.boosting`: Weka's AdaBoost.M1;
- :mod:`.stacking`: stacking's base layer, shared by the three stacking models.

Nothing here imports the rest of :mod:`cloudsig.learning`.
"""
