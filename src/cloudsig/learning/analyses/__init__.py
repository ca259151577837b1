"""The study's analyses of the features (Section 5.3 and beyond): attribute groups and the
impact analyses (:mod:`.impact`), Weka's information-gain ranking (:mod:`.infogain`) and the
population / bins ablation (:mod:`.ablation`).
"""
