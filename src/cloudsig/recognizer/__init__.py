"""The recognizer: a model for the user's own data, saved, described and applied.

- :mod:`.training`: a vector and a model chosen by nested cross-validation (beyond the text);
- :mod:`.final_model`: the best model of each feature vector, trained on every object;
- :mod:`.persistence`: skops model files with checked metadata (never pickle);
- :mod:`.card`: the model card stored in a model file;
- :mod:`.predict`: new files through the workflow's own cloud and feature path.

It sits above :mod:`cloudsig.learning` and imports it; nothing in ``learning`` imports it.
"""
