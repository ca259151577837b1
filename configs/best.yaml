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
# - the model: a random forest of 500 trees (Weka's K = int(log2 M) + 1 features a split), the best
#   of the candidates of benchmarks/select_recognizer.py by 10-fold CV on ModelNet10's training
#   split with the faithful features (bagging of 10 trees 0.830, forests of 10 / 100 / 500 trees
#   0.765 / 0.830 / 0.834).
learning:
  models: [forest]
  hyperparameters:
    forest: {n_estimators: 500, max_features: log2+1}
