# The small end-to-end configuration of the test suite: 6 classes x 4 objects, few points.
dataset:
  classes: [wine_glass, chair, mug, car, clip, glass_bottle]
  max_per_class: 4
  scan_fraction: 0.25
cloud:
  n_points: 1500
descriptors:
  D1: {sampling_rate: 0.5, bins: 32}
  D2: {sampling_rate: 0.5, bins: 32}
  A1: {sampling_rate: 0.5, bins: 32}
  A2: {sampling_rate: 0.5, bins: 32}
  T1: {sampling_rate: 0.5, bins: 32}
  T2: {sampling_rate: 0.5, bins: 32}
  Ar1: {sampling_rate: 0.5, bins: 32}
  Ar2: {sampling_rate: 0.5, bins: 32}
  V1: {sampling_rate: 0.5, bins: 32}
  V2: {sampling_rate: 0.5, bins: 32}
invariance:
  n_objects: 2
  n_trials: 1
stability:
  n_objects: 6
  n_repeats: 2
ablation:
  sampling_rates: [0.5, 2.0]
  bins: [32]
  model: tree
  max_per_class: null
learning:
  models: [tree, forest, boosting_tree, mlp, stacking_tree, stacking_mlp]
  hyperparameters:
    mlp: {hidden: a, learning_rate: 0.3, momentum: 0.2, epochs: 60, batch_size: 32}
    stacking: {cv_folds: 2}
evaluation:
  protocol: cv
  cv: {folds: 4, repeats: 1}
shape_functions: {enabled: true, n_triples: 2000, grid: 16, bins: 8}
views: {enabled: true, grid: 4}
recognizer:               # the recognizer stage with a small catalog (the choice is tested in test_selection)
  choice: auto
  vectors: [fourier_polynomial, ensemble_polynomial, view_polynomial]
  populations: [{sampling_rate: 2.0, bins: 32}]   # FP at 2 N tuples, 32 bins, too (recognizer_population)
  models:
    forest_20: {model: forest, hyperparameters: {forest: {n_estimators: 20}}}
    tree: {model: tree}
  folds: {small: 2, large: 2, outer_small: 2, outer_large: 2, large_from_rows: 1000}
  halving: {factor: 2, finalists: 2, min_rows_per_class: 2}
  threads: 1
