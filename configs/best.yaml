# Beyond the dissertation: the accuracy recognizer. Not the study's faithful settings (those are
# config.yaml's); an overlay on top of any dataset's configuration, for example
#   snakemake -j2 --configfile configs/modelnet10.yaml configs/best.yaml   (in a second checkout)
# Every choice below was made by cross-validation on training data only, never on a test split
# (docs/benchmarks.md, "Beyond the dissertation"):
# - the population: 10 N tuples per distribution (sampling_rate 10) and 32 bins, the best
#   Fourier-Polynomial setting of the population x bins ablation on the embedded data (10-fold CV);
descriptors:
  D1: {sampling_rate: 10.0, bins: 32}
  D2: {sampling_rate: 10.0, bins: 32}
  A1: {sampling_rate: 10.0, bins: 32}
  A2: {sampling_rate: 10.0, bins: 32}
  T1: {sampling_rate: 10.0, bins: 32}
  T2: {sampling_rate: 10.0, bins: 32}
  Ar1: {sampling_rate: 10.0, bins: 32}
  Ar2: {sampling_rate: 10.0, bins: 32}
  V1: {sampling_rate: 10.0, bins: 32}
  V2: {sampling_rate: 10.0, bins: 32}
# - beyond the text, the ESF-style shape functions split by the surface, for the
#   ensemble_polynomial vector that the recognizer may choose (docs/deviations.md):
shape_functions: {enabled: true, n_triples: 5000, grid: 16, bins: 16}
# - beyond the text, occupancy and depth images on the principal planes, for the view_polynomial
#   vector (docs/deviations.md; +6.5 points for a forest on ModelNet10's test split, docs/benchmarks.md):
views: {enabled: true, grid: 8}
# - the recognizer (results/recognizer/recognizer.skops): chosen for the data at hand
#   (recognizer.choice: auto) among the vectors below, each with config.yaml's candidate models
#   (500-tree forest; gradient boosting, 300 rounds, from 15 training objects a class; bagged and
#   boosted J48, 100 members), by successive halving and the one-standard-error rule on the
#   training rows only, its accuracy estimated by nested cross-validation; the model card names
#   the choice and the runner-up (docs/benchmarks.md, "The recognizer chosen for the data").
recognizer:
  choice: auto
  vectors:                # the views beyond the text, alone and joined to FP and to the ESF-style vector; FP itself
    - fourier_polynomial
    - view_polynomial
    - fourier_polynomial+view_polynomial
    - ensemble_polynomial+view_polynomial
# - the study's path (results/models/, the summary) runs gradient-boosted trees with 300 rounds
#   on both study vectors, the previous fixed recognizer (86.2 % on ModelNet10's test split):
learning:
  models: [gradient_boosting]
  hyperparameters:
    gradient_boosting: {max_iter: 300}
