# The feature settings `cloudsig features` uses without --config or --model: the workflow's
# defaults (config.yaml), packaged so that the command works from any directory. A test keeps
# the two equal.
seed: 20161212
normalization: {cube_side: 1.0, align: none}
size_classes:
  thresholds_cm3: [200, 1000, 100000, 10000000]
descriptors:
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
fits: {order: 8, poly_degree: 5, stored_digits: 6, style: well_posed}
symmetry: {sphere_fraction: 0.05, rotation_deg: 15.0, n_rotations: 4}
cloud:
  n_points: 10000
  method: uniform
  resample_point_clouds: false
  grid_bits: 30
  scan: {n_horizontal: 8, n_vertical: 4, distance_factor: 3.0, depth_noise: 0.002,
    pose_drift_deg: 1.0, pose_drift_m: 0.005, icp_max_distance: 0.05, icp_iterations: 30,
    pose_grid_bits: 20}
dataset: {units: m, max_file_mb: 256}
