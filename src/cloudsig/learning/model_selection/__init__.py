"""Cross-validation: Weka's folds (:mod:`.folds`), one model's evaluation (:mod:`.evaluation`)
and the nested choice among candidates (:mod:`.selection`).
"""
