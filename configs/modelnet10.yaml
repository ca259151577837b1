# ModelNet10 as 1 024-point clouds (../shared/datasets/modelnet10-pcd1024), official split.
#   snakemake -j2 --scheduler greedy --configfile configs/modelnet10.yaml   (in a second checkout: README)
# The coordinates are unitless mesh coordinates; `units: m` keeps them as they are, so the
# size class (by bounding-box volume) is not meaningful in real-world terms here.
dataset:
  kind: folder
  root: ../shared/datasets/modelnet10-pcd1024
  units: m
  extensions: [".pcd"]
  on_bad_object: skip
  max_per_class: null     # set e.g. 40 for a quicker run (cap per class and split)
cloud:
  n_points: 1024
  resample_point_clouds: false
evaluation:
  protocol: holdout
  train_cv: true          # also 10-fold CV of the train split: the summary's claims (about 11x the learning fits; max_per_class: 30 runs at the study's size)
invariance:
  n_objects: 10
  n_trials: 1
ablation:
  max_per_class: 60       # the eight settings beyond the run's own re-fit every distribution: 600 training objects (60 a class), 10-fold CV
