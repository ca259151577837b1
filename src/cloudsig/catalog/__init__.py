"""The study catalog: the single source of the study's vocabulary."""
