"""What the evaluations are measured with: Weka's measures (:mod:`.weka`) and the statistics
of the verdicts: how sure a cross-validated score is (:mod:`.uncertainty`: corrected standard
errors and intervals, the one-standard-error rule) and whether one model beat another
(:mod:`.paired_tests`).
"""
