"""The study catalog: the single source of the study's vocabulary.

Every name the study uses in more than one place is written down once here:

- :mod:`cloudsig.catalog.descriptors`: the ten shape distributions (group, measure, points per
  tuple, fit families, axis label, figure numbers), the fit families and their coefficient
  names, the size classes, the two feature vectors and the attribute groups of Section 5.3;
- :mod:`cloudsig.catalog.models`: the twelve models of Section 5.2 (family, label, the
  hyperparameter sections each reads);
- :mod:`cloudsig.catalog.figures`: the figure and table catalogue (numbers, file stems, labels);
- :mod:`cloudsig.catalog.layout`: the layout of a run's ``results/`` folder;
- ``dissertation_numbers.yaml``: the dissertation's published numbers (the summary's claims).

The modules are pure Python with no third-party imports, so the workflow reads them when the
Snakefile is parsed. This ``__init__`` imports nothing on purpose: a stage's code digest
(:func:`cloudsig.provenance.code_digest`) takes the modules it imports, so the features stage
depends on the descriptor catalogue and not on the figure catalogue.
"""
