$schema: "https://json-schema.org/draft/2020-12/schema"
title: cloudsig workflow configuration
description: Every tunable of the cloudsig study. Unknown keys are errors.
type: object
additionalProperties: false
$defs:
  descriptor:
    type: object
    additionalProperties: false
    description: Parameters of one shape distribution (4.3.5).
    properties:
      sampling_rate:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        description: Population of sampled tuples as a multiple of the number of points (0.5 = the dissertation's 50 %).
      bins:
        type: integer
        minimum: 8
        maximum: 4096
        description: Number of histogram bins over the descriptor's support.
    required: [sampling_rate, bins]
properties:
  seed:
    type: integer
    minimum: 0
    description: Global seed; every random step derives its seed from it.
  dataset:
    type: object
    additionalProperties: false
    properties:
      kind:
        enum: [synthetic, folder]
        description: synthetic = the embedded 50-class generator; folder = a user dataset under root.
      root:
        type: [string, "null"]
        description: Dataset folder laid out as <root>/<class>/[train|test/]<name>.<ext> (kind folder).
      units:
        enum: [m, cm, mm]
        description: Units of the input coordinates.
      extensions:
        type: array
        items: {enum: [".off", ".ply", ".obj", ".stl", ".pcd", ".xyz", ".npy"]}
        minItems: 1
        description: File extensions read from a folder dataset.
      max_file_mb:
        type: number
        exclusiveMinimum: 0
        description: Largest input file read (MB); a larger one is a bad object ("file too large"), refused before it is read.
      on_bad_object:
        enum: [fail, skip]
        description: fail stops naming the file; skip excludes it and lists it in results/dataset/excluded.tsv.
      classes:
        type: [array, "null"]
        items: {type: string}
        description: Keep only these classes (null = all).
      max_per_class:
        type: [integer, "null"]
        minimum: 1
        description: Cap on objects per class and split (null = all).
      scan_fraction:
        type: number
        minimum: 0
        maximum: 1
        description: Synthetic data only, the share of objects made by the simulated scanner.
    required: [kind, units, on_bad_object]
  cloud:
    type: object
    additionalProperties: false
    properties:
      n_points:
        type: integer
        minimum: 16
        maximum: 10000000
        description: Points sampled per object.
      method:
        enum: [uniform, poisson]
        description: Surface sampling method.
      resample_point_clouds:
        type: boolean
        description: Resample inputs that are already point clouds to n_points.
      grid_bits:
        type: [integer, "null"]
        minimum: 8
        maximum: 50
        default: null
        description: Points snapped to a grid of 2^-grid_bits of the cloud's extent, so that the same points are stored on every machine; null = unsnapped.
      scan:
        type: object
        additionalProperties: false
        description: Scanner simulation (Sections 3.3-3.4).
        properties:
          n_horizontal: {type: integer, minimum: 1, description: Views on the horizontal ring.}
          n_vertical: {type: integer, minimum: 0, description: Views on the vertical passes.}
          distance_factor: {type: number, exclusiveMinimum: 1, description: Device distance over object radius.}
          depth_noise: {type: number, minimum: 0, description: Depth noise sigma relative to the object radius.}
          pose_drift_deg: {type: number, minimum: 0, description: Rotational pose drift sigma in degrees.}
          pose_drift_m: {type: number, minimum: 0, description: Translational drift sigma relative to the object radius.}
          icp_max_distance: {type: number, exclusiveMinimum: 0, description: ICP correspondence distance relative to the object radius.}
          icp_iterations: {type: integer, minimum: 1, description: ICP iterations per view.}
          pose_grid_bits: {type: [integer, "null"], minimum: 1, description: "Bits of the grid the registered pose is rounded to after every ICP step (null: not rounded)."}
    required: [n_points, method]
  normalization:
    type: object
    additionalProperties: false
    properties:
      cube_side: {type: number, exclusiveMinimum: 0, description: Side l of the fixed normalization cube (4.3.4).}
      align: {enum: [none, pca], description: none = the dissertation; pca = rotate to principal axes first.}
    required: [cube_side, align]
  size_classes:
    type: object
    additionalProperties: false
    properties:
      thresholds_cm3:
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 4
        maxItems: 4
        description: Table 4.2's four bounding-box volume thresholds in cm3, increasing.
    required: [thresholds_cm3]
  descriptors:
    type: object
    additionalProperties: false
    properties:
      D1: {$ref: "#/$defs/descriptor"}
      D2: {$ref: "#/$defs/descriptor"}
      A1: {$ref: "#/$defs/descriptor"}
      A2: {$ref: "#/$defs/descriptor"}
      T1: {$ref: "#/$defs/descriptor"}
      T2: {$ref: "#/$defs/descriptor"}
      Ar1: {$ref: "#/$defs/descriptor"}
      Ar2: {$ref: "#/$defs/descriptor"}
      V1: {$ref: "#/$defs/descriptor"}
      V2: {$ref: "#/$defs/descriptor"}
    required: [D1, D2, A1, A2, T1, T2, Ar1, Ar2, V1, V2]
  fits:
    type: object
    additionalProperties: false
    properties:
      order: {type: integer, minimum: 1, maximum: 8, description: Order of gauss / sin / fourier (8 in Appendix A).}
      poly_degree: {type: integer, minimum: 1, maximum: 5, description: Degree of the Poly(n,n) surface.}
      stored_digits:
        type: [integer, "null"]
        minimum: 3
        maximum: 17
        default: null
        description: Significant digits of every stored feature value (fit coefficients, R2, RMSE, symmetry); null = full precision.
      style:
        enum: [well_posed, matlab]
        default: well_posed
        description: >-
          How gauss and sin are fitted: well_posed (centres fixed on the slice grid, frequencies on
          the cycle grid; docs/deviations.md) or matlab (MATLAB's free gauss8 / sin8 as the text ran
          them, the configs/dissertation-fits.yaml overlay). fourier and poly are the same in both.
    required: [order, poly_degree]
  symmetry:
    type: object
    additionalProperties: false
    properties:
      sphere_fraction: {type: number, exclusiveMinimum: 0, maximum: 1, description: Small-sphere radius over enclosing-sphere radius.}
      rotation_deg: {type: number, description: Rotation step theta in degrees.}
      n_rotations: {type: integer, minimum: 1, description: Number of rotations averaged.}
    required: [sphere_fraction, rotation_deg, n_rotations]
  shape_functions:
    type: object
    additionalProperties: false
    description: >-
      Beyond the dissertation: the ESF-style shape functions split by the surface (inside,
      outside, mixed) on a voxel grid, the histograms of the ensemble_polynomial vector
      (cloudsig.features.shape_functions). Off in the study; configs/best.yaml turns them on.
    default: {enabled: false, n_triples: 5000, grid: 16, bins: 16}
    properties:
      enabled: {type: boolean, default: false, description: Compute the shape functions for every object.}
      n_triples: {type: integer, minimum: 10, default: 5000, description: Random point triples per object (three lines each).}
      grid: {type: integer, minimum: 4, maximum: 128, default: 16, description: Voxels a side (coarser for sparse clouds).}
      bins: {type: integer, minimum: 2, maximum: 256, default: 16, description: Bins of each of the ten histograms.}
  views:
    type: object
    additionalProperties: false
    description: >-
      Beyond the dissertation: occupancy and depth images of the cloud on its three principal
      planes, the attributes of the view_polynomial vector (cloudsig.features.views). Off in
      the study.
    default: {enabled: false, grid: 8}
    properties:
      enabled: {type: boolean, default: false, description: Compute the views for every object.}
      grid: {type: integer, minimum: 1, maximum: 64, default: 8, description: Cells a side of each image (6 grid^2 attributes).}
  recognizer:
    type: object
    additionalProperties: false
    description: >-
      Beyond the dissertation: the recognizer chosen for the data by nested cross-validation on
      the training rows only (cloudsig.recognizer.training); results/recognizer/.
    properties:
      choice: {enum: [none, auto], description: "none: no recognizer stage (the study); auto: choose one."}
      vectors:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^[a-z_]+(:rate[0-9.e-]+_bins[0-9]+)?(\\+[a-z_]+(:rate[0-9.e-]+_bins[0-9]+)?)*$"}
        description: >-
          Candidate vectors, study vectors or vectors beyond the text, joined by "+"; a part that
          depends on the shape distributions may be marked ":rate<r>_bins<b>" (computed at that
          population and bin count).
      populations:
        type: array
        uniqueItems: true
        items:
          type: object
          additionalProperties: false
          properties:
            sampling_rate: {type: number, exclusiveMinimum: 0, description: Tuples per point.}
            bins: {type: integer, minimum: 2}
          required: [sampling_rate, bins]
        description: >-
          Population settings of the ablation as candidates: every vector is also tried with its
          shape distributions re-computed at each of these settings (results/recognizer/populations/).
      models:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            model: {type: string}
            hyperparameters: {type: object}
            min_rows_per_class: {type: number, minimum: 0, description: A candidate only for training data with at least this many objects a class on average.}
          required: [model]
        description: Candidate models by name, each a model of the catalog and its hyperparameter sections.
      folds:
        type: object
        additionalProperties: false
        properties:
          small: {type: integer, minimum: 2}
          large: {type: integer, minimum: 2}
          outer_small: {type: integer, minimum: 2}
          outer_large: {type: integer, minimum: 2}
          large_from_rows: {type: integer, minimum: 1}
        required: [small, large, outer_small, outer_large, large_from_rows]
      halving:
        type: object
        additionalProperties: false
        properties:
          factor: {type: integer, minimum: 2}
          finalists: {type: integer, minimum: 1}
          min_rows_per_class: {type: integer, minimum: 1}
          min_members:
            type: [integer, "null"]
            minimum: 1
            default: 10
            description: Halve on the ensemble's size as well as the rows - each early round scores every ensemble with 1/factor of its own members per round still to come, at least this many (trees, bag members, boosting rounds), the rows growing first and the size last; null halves on the rows alone.
          warm_start:
            type: boolean
            default: true
            description: Halving on the ensemble's size grows each survivor's fold ensembles instead of refitting them; the scores and the choice are the same either way (false only to measure what it saves).
        required: [factor, finalists, min_rows_per_class]
      threads: {type: integer, minimum: 1}
      soft_vote:
        type: boolean
        default: true
        description: The finalists' soft vote (their temperature-scaled probabilities averaged) is one more finalist, scored on the same folds and chosen by the same one-standard-error rule.
      confidence:
        type: object
        additionalProperties: false
        description: Calibration of the recognizer's probabilities and its "unknown" answer, fitted on out-of-fold predictions of the training rows only (cloudsig.recognizer.confidence).
        default: {folds: 5, keep_correct: 0.95, bins: 10, reject: true}
        properties:
          folds: {type: integer, minimum: 2, default: 5, description: Folds of the cross-fit that chooses among the calibrations; the probabilities are the choice's last-round out-of-fold ones of the training rows (a study model, its run's).}
          keep_correct: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.95, description: "The operating point: 'unknown' below the top probability that keeps this share of the correct out-of-fold answers."}
          bins: {type: integer, minimum: 2, default: 10, description: Equal-width bins of the expected calibration error and the reliability diagram.}
          reject: {type: boolean, default: true, description: "Whether predict answers 'unknown' below the threshold by default."}
    required: [choice, vectors, models, folds, halving, threads]
  execution:
    type: object
    additionalProperties: false
    description: How the per-object work is cut into workflow jobs (results do not depend on it).
    default: {objects_per_job: 25, max_batches: 500}
    properties:
      max_batches:
        type: [integer, "null"]
        minimum: 1
        default: 500
        description: >-
          Most per-object batches a stage is cut into: a larger dataset doubles objects_per_job
          until it fits (planning 4 000 batch rules costs Snakemake tens of seconds). null = no
          limit.
      objects_per_job:
        type: integer
        minimum: 1
        default: 25
        description: >-
          Objects per cloud / features job, on average (one process computes the whole batch;
          batches are stable when objects are added or removed). 1 gives one job per object.
  invariance:
    type: object
    additionalProperties: false
    properties:
      n_objects: {type: integer, minimum: 1, description: Objects sampled for the invariance report.}
      n_trials: {type: integer, minimum: 1, description: Random transforms per object.}
  stability:
    type: object
    additionalProperties: false
    description: The coefficient-stability report (results/reports/stability.*).
    properties:
      n_objects: {type: integer, minimum: 2, description: Objects sampled for the report, spread over classes.}
      n_repeats: {type: integer, minimum: 2, description: Re-computations per object (new tuple seed, random rotation).}
  ablation:
    type: object
    additionalProperties: false
    description: The population x bins ablation (results/reports/ablation_population_bins.*).
    properties:
      sampling_rates:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: number, exclusiveMinimum: 0, maximum: 100}
        description: Populations, as tuples per point (0.5 = the dissertation's 50 %); one job each, its tuples binned at every bin count.
      bins:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 8, maximum: 4096}
        description: Histogram bin counts.
      model:
        enum: [tree, mlp, forest, bagging_tree, bagging_mlp, bagging_forest, boosting_tree, boosting_mlp,
               boosting_forest, stacking_tree, stacking_mlp, stacking_forest]
        description: The fixed model evaluated on both vectors for every setting.
      max_per_class:
        type: [integer, "null"]
        minimum: 1
        description: null = every object; or a cap per class (and split) on the objects the ablation uses.
  learning:
    type: object
    additionalProperties: false
    properties:
      vectors:
        type: array
        items: {enum: [fourier_polynomial, gaussian_sinusoid_polynomial]}
        minItems: 1
        description: Feature vectors to learn from.
      models:
        type: array
        minItems: 1
        items:
          enum: [tree, mlp, forest, bagging_tree, bagging_mlp, bagging_forest, boosting_tree, boosting_mlp,
                 boosting_forest, stacking_tree, stacking_mlp, stacking_forest, gradient_boosting, linear]
        description: >-
          Models to cross-validate: the twelve of Chapter 5, or gradient_boosting or linear (beyond
          the dissertation: the model of configs/best.yaml, and a logistic regression).
      threads: {type: integer, minimum: 1, description: Threads per model run.}
      hyperparameters:
        type: object
        additionalProperties: false
        description: Hyper-parameters, the dissertation's / Weka's values by default.
        properties:
          tree:
            type: object
            additionalProperties: false
            properties:
              criterion: {enum: [entropy, gini]}
              min_samples_leaf: {type: integer, minimum: 1}
              collapse: {type: boolean, description: Apply J48's collapse rule when counting leaves and nodes.}
          mlp:
            type: object
            additionalProperties: false
            properties:
              hidden: {type: [string, integer], description: "'a' = (attributes + classes) / 2, or a number of hidden nodes."}
              learning_rate: {type: number, exclusiveMinimum: 0}
              momentum: {type: number, minimum: 0, maximum: 1}
              epochs: {type: integer, minimum: 1}
              batch_size: {type: integer, minimum: 1}
              implementation: {enum: [numpy, sklearn], description: "numpy = cloudsig's own trainer (default, ~4x faster); sklearn = MLPClassifier."}
          forest:
            type: object
            additionalProperties: false
            properties:
              n_estimators: {type: integer, minimum: 1}
              max_features: {type: [string, integer], description: "'log2+1' = Weka's K = int(log2 M) + 1."}
          bagging:
            type: object
            additionalProperties: false
            properties:
              n_estimators: {type: integer, minimum: 1}
              max_samples: {type: number, exclusiveMinimum: 0, maximum: 1}
          boosting:
            type: object
            additionalProperties: false
            properties:
              n_estimators: {type: integer, minimum: 1}
          stacking:
            type: object
            additionalProperties: false
            properties:
              cv_folds: {type: integer, minimum: 2}
          gradient_boosting:
            type: object
            additionalProperties: false
            description: scikit-learn's HistGradientBoostingClassifier (beyond the dissertation), early stopping off.
            properties:
              max_iter: {type: integer, minimum: 1, description: Boosting rounds (one tree per class each).}
              learning_rate: {type: number, exclusiveMinimum: 0}
              max_leaf_nodes: {type: integer, minimum: 2}
              min_samples_leaf: {type: integer, minimum: 1}
              l2_regularization: {type: number, minimum: 0}
          linear:
            type: object
            additionalProperties: false
            description: A multinomial logistic regression on standardized attributes (beyond the dissertation; a recognizer candidate).
            properties:
              C: {type: number, exclusiveMinimum: 0, description: Inverse L2 penalty.}
              max_iter: {type: integer, minimum: 1, description: Iterations of the lbfgs solver.}
  evaluation:
    type: object
    additionalProperties: false
    properties:
      protocol: {enum: [cv, holdout], description: cv = stratified k-fold; holdout = the dataset's train/test split.}
      seed:
        type: [integer, "null"]
        default: null
        description: Seed of the CV folds and the learners (Weka's -s); null = the global seed. Changing it changes the folds, not the data.
      train_cv:
        type: boolean
        default: true
        description: Holdout only. Also cross-validate the train split with the cv section's folds and repeats (learned on training rows only); the reproduction summary pairs its fold-based claims on these folds. About folds+1 times the learning stage's fits.
      cv:
        type: object
        additionalProperties: false
        properties:
          folds: {type: integer, minimum: 2}
          repeats: {type: integer, minimum: 1}
  verdicts:
    type: object
    additionalProperties: false
    default: {}
    properties:
      alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05, description: Significance level of every test in the reproduction summary.}
      margin_pp: {type: number, minimum: 0, default: 5.0, description: Equivalence margin for accuracies in percentage points; a sameness claim holds when the 1 - 2 alpha interval lies inside it (two one-sided tests).}
      margin_roc: {type: number, minimum: 0, default: 0.02, description: Equivalence margin for weighted ROC areas.}
      margin_relative: {type: number, minimum: 0, default: 0.10, description: Equivalence margin for counts, as a share of the published count.}
  impact:
    type: object
    additionalProperties: false
    properties:
      selection_rule: {enum: [accuracy_then_roc], description: Rule that picks each vector's best model.}
  figures:
    type: object
    additionalProperties: false
    properties:
      example_objects:
        type: array
        items: {type: string}
        description: Classes whose first object illustrates Chapter 4's figures.
      style:
        type: object
        additionalProperties: false
        properties:
          dpi: {type: integer, minimum: 50, maximum: 600}
          font_size: {type: number, minimum: 4, maximum: 30}
          cmap: {type: string}
required: [seed, dataset, cloud, normalization, size_classes, descriptors, fits, symmetry, learning, evaluation]
