"""What the evaluations are measured with: Weka's measures (:mod:`.weka`) and the statistics
of the verdicts, uncertainty of CV accuracies and paired tests (:mod:`.significance`).
"""
