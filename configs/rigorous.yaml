# Rigorous evaluation: every model run, stacking base layer, impact analysis and ablation setting
# by 10 x 10-fold cross-validation (Weka Experimenter's default) instead of the dissertation's one
# 10-fold run. Every paired test of results/report/summary.md then has 100 paired fold values,
# and every accuracy's standard error shrinks (docs/deviations.md, "Verdicts by evidence").
#
# It costs about ten times the learning stage (docs/benchmarks.md, "What repeats cost"); run it
# in a second checkout, so that the default run's results stay as they are:
#   git clone . ../cloudsig-rigorous && cd ../cloudsig-rigorous
#   PYTHONPATH=$PWD/src snakemake -j2 --configfile configs/rigorous.yaml
# Table 5.1's faithful single run is the default configuration's.
evaluation:
  cv:
    repeats: 10
