# The dissertation's published numbers and claims, transcribed once (Chapters 3-5).
# cloudsig.reproduction compares each entry with the value computed from a run's results;
# nothing in this file is ever copied into a result as "this run's value".
#
# Every claim: id (unique; cloudsig.reproduction has one rule per id), section (where the
# number or sentence is printed), claim (what the dissertation says), value (the published
# number or answer), kind (how the comparison is made, see cloudsig.reproduction.RULES).
# Percentages are given in percent, ROC areas as fractions, times in seconds, boxes in mm.
source: "Recognizing objects from their 3-D point clouds (dissertation), Chapters 3-5"
claims:
  # ---------------------------------------------------------------- Chapter 3 (dataset)
  - {id: dataset.n_objects, section: "3.5", kind: exact, value: 300,
     claim: "The dataset has 300 objects"}
  - {id: dataset.n_classes, section: "3.5, Table 3.1", kind: exact, value: 50,
     claim: "The objects belong to 50 classes"}
  - {id: dataset.largest_class, section: "Table 3.1", kind: text, value: car,
     claim: "car is the class with the most instances (24)"}

  # ---------------------------------------------------------------- Chapter 4 (features)
  - {id: bbox.boot, section: "4.3.2, Table 4.1", kind: bbox, value: [142.5, 337.1, 300.6],
     claim: "Bounding box of the boot (length, width, height, mm)"}
  - {id: bbox.chair, section: "4.3.2, Table 4.1", kind: bbox, value: [488.3, 865.5, 611.7],
     claim: "Bounding box of the chair (mm)"}
  - {id: bbox.clip, section: "4.3.2, Table 4.1", kind: bbox, value: [9.2, 0.9, 34.1],
     claim: "Bounding box of the clip (mm)"}
  - {id: bbox.glass_bottle, section: "4.3.2, Table 4.1", kind: bbox, value: [44.4, 171.1, 44.4],
     claim: "Bounding box of the glass bottle (mm)"}
  - {id: bbox.truck, section: "4.3.2, Table 4.1", kind: bbox, value: [1855.8, 1730.2, 4623.1],
     claim: "Bounding box of the truck (mm)"}
  - {id: size_class.clip, section: "4.3.3, Table 4.2", kind: text, value: very_small,
     claim: "The clip is very small (< 200 cm3)"}
  - {id: size_class.glass_bottle, section: "4.3.3, Table 4.2", kind: text, value: small,
     claim: "The glass bottle is small (200-1,000 cm3)"}
  - {id: size_class.boot, section: "4.3.3, Table 4.2", kind: text, value: medium,
     claim: "The boot is medium (1,000-100,000 cm3)"}
  - {id: size_class.chair, section: "4.3.3, Table 4.2", kind: text, value: large,
     claim: "The chair is large (100,000-10,000,000 cm3)"}
  - {id: size_class.truck, section: "4.3.3, Table 4.2", kind: text, value: very_large,
     claim: "The truck is very large (> 10,000,000 cm3)"}
  - {id: vector.length.fourier_polynomial, section: "4.3.5, Table 4.3", kind: exact, value: 203,
     claim: "Fourier-Polynomial vector length"}
  - {id: vector.length.gaussian_sinusoid_polynomial, section: "4.3.5, Table 4.3", kind: exact, value: 263,
     claim: "Gaussian-Sinusoid-Polynomial vector length"}
  - {id: vector.per_descriptor.fourier_polynomial, section: "Table 4.3", kind: exact, value: 18,
     claim: "Fourier-Polynomial: 18 coefficients per descriptor (x 10)"}
  - {id: vector.per_descriptor.gaussian_sinusoid_polynomial, section: "Table 4.3", kind: exact, value: 24,
     claim: "Gaussian-Sinusoid-Polynomial: 24 coefficients per descriptor (x 10)"}
  - {id: vector.poly, section: "Table 4.3", kind: exact, value: 21,
     claim: "21 Poly(5,5) surface coefficients in both vectors"}
  - {id: vector.nominal, section: "Table 4.3", kind: exact, value: 1,
     claim: "Size class is the only nominal attribute of both vectors"}

  # ---------------------------------------------------------------- 5.2.1 primitive models, Table 5.1
  - {id: tree.accuracy.fourier_polynomial, section: "5.2.1, Table 5.1", kind: percent, value: 75.00,
     claim: "Decision tree accuracy, Fourier-Polynomial"}
  - {id: tree.accuracy.gaussian_sinusoid_polynomial, section: "5.2.1, Table 5.1", kind: percent, value: 76.00,
     claim: "Decision tree accuracy, Gaussian-Sinusoid-Polynomial"}
  - {id: tree.build_time_s.fourier_polynomial, section: "Table 5.1", kind: seconds, value: 0.34,
     claim: "Decision tree building time (s), Fourier-Polynomial"}
  - {id: tree.build_time_s.gaussian_sinusoid_polynomial, section: "Table 5.1", kind: seconds, value: 0.62,
     claim: "Decision tree building time (s), Gaussian-Sinusoid-Polynomial"}
  - {id: tree.n_leaves.fourier_polynomial, section: "Table 5.1", kind: count, value: 54,
     claim: "Decision tree #leaves, Fourier-Polynomial"}
  - {id: tree.n_leaves.gaussian_sinusoid_polynomial, section: "Table 5.1", kind: count, value: 52,
     claim: "Decision tree #leaves, Gaussian-Sinusoid-Polynomial"}
  - {id: tree.n_nodes.fourier_polynomial, section: "Table 5.1", kind: count, value: 104,
     claim: "Decision tree #nodes, Fourier-Polynomial"}
  - {id: tree.n_nodes.gaussian_sinusoid_polynomial, section: "Table 5.1", kind: count, value: 100,
     claim: "Decision tree #nodes, Gaussian-Sinusoid-Polynomial"}
  - {id: tree.weighted_roc_auc.fourier_polynomial, section: "Table 5.1", kind: roc, value: 0.886,
     claim: "Decision tree average ROC area, Fourier-Polynomial"}
  - {id: tree.weighted_roc_auc.gaussian_sinusoid_polynomial, section: "Table 5.1", kind: roc, value: 0.890,
     claim: "Decision tree average ROC area, Gaussian-Sinusoid-Polynomial"}
  - {id: tree.n_correct.fourier_polynomial, section: "Table 5.1", kind: count, value: 225,
     claim: "Decision tree #correctly classified, Fourier-Polynomial"}
  - {id: tree.n_correct.gaussian_sinusoid_polynomial, section: "Table 5.1", kind: count, value: 228,
     claim: "Decision tree #correctly classified, Gaussian-Sinusoid-Polynomial"}
  - {id: tree.n_incorrect.fourier_polynomial, section: "Table 5.1", kind: count, value: 75,
     claim: "Decision tree #incorrectly classified, Fourier-Polynomial"}
  - {id: tree.n_incorrect.gaussian_sinusoid_polynomial, section: "Table 5.1", kind: count, value: 72,
     claim: "Decision tree #incorrectly classified, Gaussian-Sinusoid-Polynomial"}
  - {id: tree.root, section: "5.2.1, 5.3.1", kind: qualitative, value: "size class, both vectors",
     claim: "Size class is the root of the decision tree on both vectors"}
  - {id: tree.first_level_symmetry, section: "5.2.1, 5.3.1", kind: qualitative, value: "symmetry, both vectors",
     claim: "Degree of symmetry is in the tree's first level below the root on both vectors"}
  - {id: tree.first_level.fourier_polynomial, section: "5.3.1", kind: set, value: [symmetry, A2, Ar2, V2],
     claim: "First-level attributes of the Fourier-Polynomial tree"}
  - {id: tree.first_level.gaussian_sinusoid_polynomial, section: "5.3.1", kind: set, value: [symmetry, A2, T2, D2],
     claim: "First-level attributes of the Gaussian-Sinusoid-Polynomial tree"}
  - {id: mlp.hidden.fourier_polynomial, section: "5.2.1 (Neural Networks)", kind: exact, value: 127,
     claim: "Hidden sigmoid nodes of the Fourier-Polynomial network"}
  - {id: mlp.hidden.gaussian_sinusoid_polynomial, section: "5.2.1 (Neural Networks)", kind: exact, value: 157,
     claim: "Hidden sigmoid nodes of the Gaussian-Sinusoid-Polynomial network"}
  - {id: primitive.best_gsp, section: "5.2.1 (Evaluation)", kind: qualitative, value: "decision tree, 76 %",
     claim: "The best primitive classifier on Gaussian-Sinusoid-Polynomial is the decision tree"}
  - {id: primitive.forest_lowest_gsp, section: "5.2.1 (Random Forest)", kind: qualitative, value: "random forest",
     claim: "On Gaussian-Sinusoid-Polynomial the random forest is the least accurate primitive model"}
  - {id: primitive.forest_fp_beats_gsp, section: "5.2.1 (Random Forest)", kind: qualitative, value: "FP > GSP",
     claim: "The Fourier-Polynomial random forest is more accurate than the Gaussian-Sinusoid-Polynomial one"}
  - {id: primitive.mlp_fp_beats_gsp, section: "5.2.1 (Neural Networks)", kind: qualitative, value: "FP > GSP",
     claim: "The Fourier-Polynomial neural network is more accurate than the Gaussian-Sinusoid-Polynomial one"}
  - {id: primitive.roc_vs_accuracy_gsp, section: "5.2.1 (Evaluation)", kind: qualitative,
     value: "net and forest: lower accuracy, higher ROC area than the tree",
     claim: "On Gaussian-Sinusoid-Polynomial the neural network and random forest are less accurate than the tree but have a larger ROC area"}
  - {id: primitive.fp_consistent, section: "5.2.1 (Evaluation)", kind: qualitative, value: "FP",
     claim: "Fourier-Polynomial behaves more consistently across the primitive classifiers"}

  # ---------------------------------------------------------------- 5.2.2 advanced models
  - {id: bagging_forest.accuracy.fourier_polynomial, section: "5.2.2 (Bagging)", kind: percent, value: 85,
     claim: "Bag of random forests on Fourier-Polynomial"}
  - {id: bagging_tree.accuracy.gaussian_sinusoid_polynomial, section: "5.2.2 (Bagging)", kind: percent, value: 83,
     claim: "Bag of decision trees on Gaussian-Sinusoid-Polynomial"}
  - {id: boosting_tree.accuracy.gaussian_sinusoid_polynomial, section: "5.2.2 (Boosting)", kind: percent, value: 85,
     claim: "Boosted decision trees on Gaussian-Sinusoid-Polynomial"}
  - {id: stacking_mlp.accuracy.fourier_polynomial, section: "5.2.2 (Stacking)", kind: percent, value: 83,
     claim: "Stacking with a neural-network meta classifier on Fourier-Polynomial"}
  - {id: boosting_tree.weighted_roc_auc.fourier_polynomial, section: "5.2.2 (Evaluation)", kind: roc, value: 0.988,
     claim: "Boosted decision trees' average ROC area on Fourier-Polynomial"}
  - {id: best.fourier_polynomial, section: "5.2.2 (Evaluation), 5.4", kind: model, value: bagging_forest,
     claim: "The best classifier on Fourier-Polynomial is the bag of random forests"}
  - {id: best.gaussian_sinusoid_polynomial, section: "5.2.2 (Evaluation), 5.4", kind: model, value: boosting_tree,
     claim: "The best classifier on Gaussian-Sinusoid-Polynomial is boosting of decision trees"}
  - {id: best_stacking, section: "5.2.2 (Stacking)", kind: qualitative, value: "stacking_mlp on FP",
     claim: "The best stacking model is the neural-network meta classifier on Fourier-Polynomial"}
  - {id: best_roc.fourier_polynomial, section: "5.2.2 (Evaluation)", kind: model, value: boosting_tree,
     claim: "Highest average ROC area on Fourier-Polynomial: boosted decision trees"}
  - {id: best_roc.gaussian_sinusoid_polynomial, section: "5.2.2 (Evaluation)", kind: model, value: bagging_tree,
     claim: "Highest average ROC area on Gaussian-Sinusoid-Polynomial: bag of decision trees"}
  - {id: ensembles_beat_primitive, section: "5.2.2 (Evaluation)", kind: qualitative, value: "both vectors",
     claim: "The best ensemble model is more accurate than the best primitive model"}
  - {id: bagging_best_family, section: "5.2.2 (Evaluation)", kind: qualitative, value: "both vectors",
     claim: "Bagging has the highest average accuracy among the ensemble methods on both vectors"}
  - {id: stacking_worst_family, section: "5.2.2 (Evaluation)", kind: qualitative, value: "both vectors",
     claim: "Stacking is the worst of the advanced learning methods"}
  - {id: fp_more_consistent, section: "5.2.2, 5.4", kind: qualitative, value: "FP",
     claim: "Fourier-Polynomial is the more consistent (reliable) feature vector across models"}
  - {id: vectors_similar, section: "5.4", kind: qualitative, value: "the two representations behave very similar",
     claim: "The two feature vectors reach similar best accuracies"}
  - {id: learnable, section: "5.2.2 (Evaluation)", kind: qualitative, value: "85 % best accuracy",
     claim: "At least one model classifies the objects well: the features are learnable"}
  - {id: invariance, section: "5.2.2 (Evaluation)", kind: qualitative, value: "invariant",
     claim: "The features are scale-, rotation- and translation-invariant"}

  # ---------------------------------------------------------------- 5.3.1 attribute selection (information gain)
  - {id: infogain.size_class_first, section: "5.3.1", kind: qualitative, value: "rank 1 on both vectors",
     claim: "Size class has the highest information gain on both vectors"}
  - {id: infogain.lowest, section: "5.3.1", kind: set, value: [A2, poly],
     claim: "A2 and the polynomial surface are the least informative descriptors on both vectors"}

  # ---------------------------------------------------------------- 5.3.2 attribute subtraction
  - {id: subtraction.accuracy.fourier_polynomial, section: "5.3.2", kind: group, value: distance,
     claim: "Removing distance (D1, D2) hurts the Fourier-Polynomial accuracy most"}
  - {id: subtraction.roc.fourier_polynomial, section: "5.3.2", kind: group, value: size_class,
     claim: "Removing size class hurts the Fourier-Polynomial ROC area most"}
  - {id: subtraction.accuracy.gaussian_sinusoid_polynomial, section: "5.3.2", kind: group, value: torsion,
     claim: "Removing torsion (T1, T2) hurts the Gaussian-Sinusoid-Polynomial accuracy most"}
  - {id: subtraction.roc.gaussian_sinusoid_polynomial, section: "5.3.2", kind: group, value: torsion,
     claim: "Removing torsion hurts the Gaussian-Sinusoid-Polynomial ROC area most"}
  - {id: subtraction.torsion_drop.gaussian_sinusoid_polynomial, section: "5.3.2", kind: percent, value: -10,
     claim: "Removing torsion changes the Gaussian-Sinusoid-Polynomial accuracy by -10 percentage points"}

  # ---------------------------------------------------------------- 5.3.3 singleton training
  - {id: singleton.distance.fourier_polynomial, section: "5.3.3", kind: percent, value: 75.67,
     claim: "Distance (D1, D2) alone, Fourier-Polynomial (best model)"}
  - {id: singleton.torsion.gaussian_sinusoid_polynomial, section: "5.3.3", kind: percent, value: 64.67,
     claim: "Torsion (T1, T2) alone, Gaussian-Sinusoid-Polynomial (best model)"}
  - {id: singleton.symmetry.fourier_polynomial, section: "5.3.3", kind: percent, value: 11.33,
     claim: "Degree of symmetry alone, Fourier-Polynomial"}
  - {id: singleton.symmetry.gaussian_sinusoid_polynomial, section: "5.3.3", kind: percent, value: 13,
     claim: "Degree of symmetry alone, Gaussian-Sinusoid-Polynomial"}
  - {id: singleton.strongest.fourier_polynomial, section: "5.3.3", kind: group, value: distance,
     claim: "Distance is the strongest singleton group on Fourier-Polynomial (accuracy and ROC area)"}
  - {id: singleton.strongest.gaussian_sinusoid_polynomial, section: "5.3.3", kind: group, value: torsion,
     claim: "Torsion is the strongest singleton group on Gaussian-Sinusoid-Polynomial (accuracy and ROC area)"}
  - {id: singleton.weakest, section: "5.3.3", kind: group, value: symmetry,
     claim: "Degree of symmetry is the weakest singleton group on both vectors"}
