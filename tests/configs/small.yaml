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
