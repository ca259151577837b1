"""Figures, tables and the reproduction summary of the dissertation, from a run's cached results.

Submodules: :mod:`~cloudsig.catalog.figures` (numbering, labels, targets; in the study catalog),
:mod:`~cloudsig.figures.style`, :mod:`~cloudsig.figures.dataset` (Chapter 3),
:mod:`~cloudsig.figures.objects` and :mod:`~cloudsig.figures.symmetry` (Chapter 4),
:mod:`~cloudsig.figures.learning` (Chapter 5), :mod:`~cloudsig.figures.tables` and
:mod:`~cloudsig.reproduction`. Nothing here imports snakemake; matplotlib is imported inside
the drawing functions with the Agg backend.
"""
