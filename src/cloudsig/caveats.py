"""Warnings about runs that complete but whose result is probably not what was meant.

They are apart from :mod:`cloudsig.errors` because that module is part of every stage's code
digest (:func:`cloudsig.provenance.code_digest`): a new warning there would re-run every stage.
"""

from __future__ import annotations

__all__ = ["CloudsigWarning"]


class CloudsigWarning(UserWarning):
    """A run that completes but whose result is probably not what was meant (a model that
    cannot learn from so few rows, say); the message says why and what to change."""
