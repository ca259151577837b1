# cloudsig workflow configuration: every tunable of the study lives here.
# Defaults follow the dissertation (Chapters 3-5) wherever it gives a value. Three it does not
# give are the project's own choices, marked "[cloudsig choice]" below and listed in
# docs/deviations.md ("Defaults the dissertation does not give"): descriptors' bins,
# cloud.n_points and dataset.scan_fraction. workflow/schemas/config.schema.yaml documents and
# validates every key. Overlays (configs/*.yaml) change a few keys.

seed: 20161212            # global seed: object seeds, sampling, scans, CV folds, model seeds

dataset:
  kind: synthetic         # synthetic (embedded 50-class generator) | folder (<root>/<class>/[train|test/]<name>.<ext>)
  root: null              # folder datasets only
  units: m                # units of the input coordinates: m | cm | mm
  extensions: [".off", ".ply", ".obj", ".stl", ".pcd", ".xyz", ".npy"]
  on_bad_object: fail     # fail: stop naming the file; skip: exclude it, list it in results/dataset/excluded.tsv
  max_file_mb: 256        # largest input file read; a larger one is a bad object (memory stays bounded)
  classes: null           # null = all classes; or a list of class names to keep
  max_per_class: null     # null = all objects; or an integer cap per class (small test runs)
  scan_fraction: 0.3      # [cloudsig choice] synthetic only: share of objects made by the simulated scanner (Section 3.3)

cloud:
  n_points: 10000         # [cloudsig choice] points per object (surface samples)
  method: uniform         # uniform (area-weighted) | poisson (blue-noise elimination)
  resample_point_clouds: false   # inputs that are already clouds: keep as given (false) or resample to n_points
  grid_bits: 30           # [cloudsig choice] points stored on a grid of 2^-30 of the cloud's extent, the same on every machine (docs/deviations.md, "Stored precision"); null = unsnapped
  scan:                   # the scanner simulation of Sections 3.3-3.4
    n_horizontal: 8       # views on the 360-degree horizontal ring
    n_vertical: 4         # views on the vertical passes
    distance_factor: 3.0  # device distance / object radius
    depth_noise: 0.002    # depth noise sigma, relative to the object radius
    pose_drift_deg: 1.0   # sigma of the rotational drift of each recorded pose
    pose_drift_m: 0.005   # sigma of the translational drift, relative to the object radius
    icp_max_distance: 0.05  # ICP correspondence distance, relative to the object radius
    icp_iterations: 30
    pose_grid_bits: 20    # [cloudsig choice] the registered pose rounded to 2^-20 after every ICP step: the same pose on every CPU ("Stored precision")

normalization:
  cube_side: 1.0          # side l of the fixed cube (4.3.4)
  align: none             # none (the dissertation) | pca (rotate to principal axes first)

size_classes:
  thresholds_cm3: [200, 1000, 100000, 10000000]   # Table 4.2: very small | small | medium | large | very large

descriptors:              # the ten shape distributions of 4.3.5; sampling_rate 0.5 is the text's, bins 64 [cloudsig choice]
  D1: {sampling_rate: 0.5, bins: 64}
  D2: {sampling_rate: 0.5, bins: 64}
  A1: {sampling_rate: 0.5, bins: 64}
  A2: {sampling_rate: 0.5, bins: 64}
  T1: {sampling_rate: 0.5, bins: 64}
  T2: {sampling_rate: 0.5, bins: 64}
  Ar1: {sampling_rate: 0.5, bins: 64}
  Ar2: {sampling_rate: 0.5, bins: 64}
  V1: {sampling_rate: 0.5, bins: 64}
  V2: {sampling_rate: 0.5, bins: 64}

fits:
  order: 8                # gauss8 / sin8 / fourier8 (Appendix A)
  poly_degree: 5          # Poly(5,5) surface
  stored_digits: 6        # [cloudsig choice] significant digits of every stored feature value (fits, R^2, RMSE, symmetry; "Stored precision"); null = full precision
  style: well_posed       # well_posed (centres on the slice grid, frequencies on the cycle grid) | matlab (the text's free gauss8 / sin8: configs/dissertation-fits.yaml)

symmetry:
  sphere_fraction: 0.05   # small-sphere radius / enclosing-sphere radius
  rotation_deg: 15.0      # rotation step theta
  n_rotations: 4          # rotations averaged (step 9)

shape_functions:          # beyond the dissertation: ESF-style inside / outside / mixed histograms (the ensemble_polynomial vector)
  enabled: false          # off in the study; configs/best.yaml turns them on
  n_triples: 5000         # random point triples per object (three lines each)
  grid: 16                # voxels a side, coarser for sparse clouds (docs/deviations.md, "Shape functions split by the surface")
  bins: 16                # bins of each of the ten histograms

views:                    # beyond the dissertation: occupancy and depth images on the principal planes (the view_polynomial vector)
  enabled: false          # off in the study
  grid: 8                 # cells a side of each image: 6 x 8 x 8 = 384 attributes

execution:
  objects_per_job: 25     # objects per cloud / features job, on average (docs/performance.md)
  max_batches: 500        # at most this many batches a stage: larger datasets double objects_per_job until they fit; null = no limit

invariance:
  n_objects: 12           # objects sampled for the invariance report
  n_trials: 3             # random rotations / translations / scalings per object

stability:                # coefficient stability report (results/reports/stability.*)
  n_objects: 100          # objects sampled, spread over classes (two per class here)
  n_repeats: 3            # re-computations per object: new tuple seed and a random rotation each

ablation:                 # population x bins (results/reports/ablation_population_bins.*)
  sampling_rates: [0.5, 2.0, 10.0]   # tuples per point: 0.5 N (the dissertation), 2 N, 10 N
  bins: [32, 64, 128]
  model: bagging_tree     # the fixed model evaluated on both vectors for every setting
  max_per_class: null     # null = every object; or a cap per class and split (large datasets)

learning:
  vectors: [fourier_polynomial, gaussian_sinusoid_polynomial]
  models: [tree, mlp, forest, bagging_tree, bagging_mlp, bagging_forest,
           boosting_tree, boosting_mlp, boosting_forest, stacking_tree, stacking_mlp, stacking_forest]
  threads: 1              # threads per model run (BLAS / OpenMP limited to this)
  hyperparameters:
    tree: {criterion: entropy, min_samples_leaf: 2, collapse: true}
    mlp: {hidden: a, learning_rate: 0.3, momentum: 0.2, epochs: 500, batch_size: 32, implementation: numpy}
    forest: {n_estimators: 10, max_features: log2+1}   # the text's 10 trees (5.2.1)
    bagging: {n_estimators: 10, max_samples: 1.0}      # Weka's -I 10: the text gives no size
    boosting: {n_estimators: 10}                       # Weka's -I 10: the text gives no size
    stacking: {cv_folds: 10}
    # beyond the dissertation (configs/best.yaml's model); scikit-learn's defaults
    gradient_boosting: {max_iter: 100, learning_rate: 0.1, max_leaf_nodes: 31, min_samples_leaf: 20, l2_regularization: 0.0}
    linear: {C: 1.0, max_iter: 2000}   # beyond the dissertation: logistic regression on standardized attributes (a recognizer candidate)

recognizer:               # beyond the dissertation: a vector and a model chosen for the data (results/recognizer/)
  choice: none            # none: no recognizer (the study); auto: chosen by nested CV on the training rows only
  vectors:                # candidate vectors; "+" joins vectors (docs/deviations.md, "The recognizer")
    - fourier_polynomial
    - gaussian_sinusoid_polynomial
    - fourier_polynomial+gaussian_sinusoid_polynomial
    - histogram_polynomial
    - fourier_polynomial+histogram_polynomial
  populations: []          # the ablation's settings as candidates: every vector also at each {sampling_rate, bins} (e.g. {sampling_rate: 2.0, bins: 32}), its distributions re-computed (results/recognizer/populations/)
  models:                 # candidate models: a model of learning.models' catalog, its hyperparameter sections, and the fewest training objects a class it is tried on
    forest_500: {model: forest, hyperparameters: {forest: {n_estimators: 500}}}
    gradient_boosting_300: {model: gradient_boosting, hyperparameters: {gradient_boosting: {max_iter: 300}}, min_rows_per_class: 15}
    bagging_tree_100: {model: bagging_tree, hyperparameters: {bagging: {n_estimators: 100}}}
    boosting_tree_100: {model: boosting_tree, hyperparameters: {boosting: {n_estimators: 100}}}
  folds:                  # folds of the inner (choice) and outer (estimate) cross-validations
    small: 5              # inner folds below large_from_rows training rows
    large: 3              # inner folds from large_from_rows rows on
    outer_small: 5
    outer_large: 3
    large_from_rows: 1500
  halving:                # successive halving of the candidates (each round keeps the best 1/factor)
    factor: 3
    finalists: 3          # candidates of the last round, on every row; the one-SE rule picks among them
    min_rows_per_class: 10   # the first round has at least this many rows a class
    min_members: 10       # halve on the ensemble's size too: early rounds score 1/factor of each one's members a round to come, at least this many (null: rows alone)
    warm_start: true      # grow the survivors' ensembles instead of refitting them (same scores and choice; false only to measure it)
  threads: 2              # worker processes for the folds (the choice does not depend on them)
  soft_vote: true         # the finalists' soft vote (temperature-scaled probabilities averaged) is one more finalist, chosen by the same rule
  confidence:             # calibrated probabilities and an "unknown" answer, from out-of-fold predictions of the training rows
    folds: 5              # folds of the cross-fit that chooses the calibration (the probabilities: the choice's out-of-fold ones of the training rows)
    keep_correct: 0.95    # operating point: "unknown" below the top probability that keeps 95 % of the correct out-of-fold answers
    bins: 10              # equal-width bins of the expected calibration error and the reliability diagram
    reject: true          # predict answers "unknown" below the threshold (cloudsig predict --no-reject answers anyway)

evaluation:
  protocol: cv            # cv (10-fold, the dissertation) | holdout (the dataset's train/test split)
  seed: null              # seed of the CV folds and the learners (Weka's -s); null = the global seed
  train_cv: true          # holdout only: also k-fold CV on the train split (the summary's paired claims); ~k+1 times the fits
  cv:
    folds: 10
    repeats: 1

verdicts:                 # how results/report/summary.md judges each claim (docs/deviations.md, "Verdicts by evidence")
  alpha: 0.05             # significance level of every test
  margin_pp: 5.0          # equivalence margin for accuracies: "the same" holds when the 90 % interval lies inside +-5 points (TOST)
  margin_roc: 0.02        # the same for weighted ROC areas
  margin_relative: 0.10   # the same for counts (the tree's leaves and nodes), as a share of the published count

impact:
  selection_rule: accuracy_then_roc   # best model: highest accuracy, ties by weighted ROC area

figures:
  example_objects: [boot, chair, clip, glass_bottle, truck]   # classes of the Chapter 4 examples
  style:
    dpi: 150
    font_size: 9
    cmap: viridis
